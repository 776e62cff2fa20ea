// Bookmarks: endoscope poses a user marks during a fly-through (a polyp, a fold to come back
// to), each with a note, kept in a run folder beside path-keyframes.json as bookmarks.json:
//   { "bookmarks": [ { "note": "fold behind the cardia",
//                      "position": [ x, y, z ], "direction": [ x, y, z ], "up": [ x, y, z ],
//                      "arc_length": 123.4 } ] }
// Position in mm (LPS), direction and up as the camera has them (normalised on reading; up is
// made orthogonal to the direction); note and arc_length (mm along the walk-through, >= 0) may
// be left out. Read strictly: an unknown key or a bad value is a lumen::ParameterError naming
// the key ("bookmarks[2].up").
#ifndef lumenBookmarks_h
#define lumenBookmarks_h

#include "lumenJson.h"
#include "lumenWalkThrough.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lumen
{
namespace rendering
{

struct Bookmark
{
  std::string Note;
  CameraPose Pose;
  double ArcLength = -1; ///< mm along the walk-through; -1: not on a path
};

constexpr const char* BookmarksFileName = "bookmarks.json";

/// The file the bookmarks of `pathFile`'s run are kept in: bookmarks.json in its folder, beside
/// path-keyframes.json (KeyframesFileFor).
std::filesystem::path BookmarksFileFor(const std::filesystem::path& pathFile);

Json BookmarksToJson(const std::vector<Bookmark>& bookmarks);

/// Strict, see the file's comment. `context` (a file name, or empty) is added to the messages.
std::vector<Bookmark> BookmarksFromJson(const Json& json, const std::string& context);

/// Writes the bookmarks atomically (staged, then renamed). Throws lumen::Error on failure.
void SaveBookmarks(const std::vector<Bookmark>& bookmarks, const std::filesystem::path& file);

/// Reads a bookmarks file; lumen::Error naming the file when it cannot be read or parsed, a
/// ParameterError naming the key (and the file) for bad content.
std::vector<Bookmark> LoadBookmarks(const std::filesystem::path& file);

} // namespace rendering
} // namespace lumen

#endif
