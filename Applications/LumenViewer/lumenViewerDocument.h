// What the viewer has open: the run's parameters (the same struct and run.json as `lumen run`),
// its results in memory, the walk-through keyframes and the bookmarks, and the folder they were
// read from. Opening reads files through the IO module; every failure is a lumen::Error that
// names the file and says why, and leaves the document as it was. No Qt here.
#ifndef lumenViewerDocument_h
#define lumenViewerDocument_h

#include "lumenBookmarks.h"
#include "lumenPipeline.h"
#include "lumenWalkThrough.h"

#include <filesystem>
#include <string>
#include <vector>

namespace lumen
{
namespace viewer
{

struct Document
{
  pipeline::RunParameters Parameters;
  pipeline::RunResult Result;
  std::vector<rendering::Keyframe> Keyframes;
  std::vector<rendering::Bookmark> Bookmarks;
  std::filesystem::path Folder; ///< the run folder it was opened from or saved to (may be empty)
  std::vector<std::string> Warnings; ///< what opening noticed (a mesh with holes, ...)
};

/// What a path on the command line or dropped on the window is.
enum class InputKind
{
  RunFolder, ///< a folder with run.json
  Volume,    ///< a volume file, a DICOM folder or a folder of slices
  Mesh,      ///< a surface (.vtp, .vtk, .stl, .ply, .obj)
  Path,      ///< a path written by `lumen path` (path*.vtp beside a surface)
  Texture,   ///< a texture image for the textured surface
};
/// Throws lumen::Error naming the file when it is missing or of no kind the viewer opens.
InputKind ClassifyInput(const std::filesystem::path& path);

/// A `lumen run` output folder: run.json and every output present (volume, mask, level set,
/// surfaces, texture, centroids, path, keyframes, bookmarks, evaluation).
Document OpenRunFolder(const std::filesystem::path& folder);

/// A new document whose source is the volume at `path` (read now, so a bad file fails here).
Document OpenVolume(const std::filesystem::path& path);

/// The built-in phantom of `size` (nothing run yet: the runner generates it).
Document NewPhantomDocument(const std::string& size = "small");

///@{
/// Put a mesh, a path or a texture into `document`. A mesh that is open or not manifold is kept
/// (the model and external views show it) with a warning saying the fly-through and the path
/// need a closed surface; a path is checked to have the walk-through's arrays; a texture needs
/// the textured surface's coordinates. Each throws lumen::Error naming the file.
void OpenMesh(Document& document, const std::filesystem::path& path);
void OpenPath(Document& document, const std::filesystem::path& path);
void OpenTexture(Document& document, const std::filesystem::path& path);
///@}

/// Writes what `lumen run` writes for the results present (and run.json, the keyframes and the
/// bookmarks) into `folder`, atomically per file; returns the lines saying what each file is.
std::vector<std::string> SaveDocument(Document& document, const std::filesystem::path& folder);

/// The stages whose results the document holds, as the runner's starting point: the first stage
/// that still has to run (Source when nothing is loaded).
pipeline::Stage FirstMissingStage(const Document& document);

} // namespace viewer
} // namespace lumen

#endif
