// Bookmarks: a JSON and a file round trip keep every pose, note and arc length, and strict
// reading names the bad key ("bookmarks[i].key") and the file.
#include "lumenBookmarks.h"
#include "lumenError.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>

using lumen::Json;
using lumen::rendering::Bookmark;

namespace
{

std::vector<Bookmark> SomeBookmarks()
{
  Bookmark a;
  a.Note = "fold behind the cardia \u2014 look again";
  a.Pose.Position = { 12.5, -40.25, -130.125 };
  a.Pose.Orientation =
    Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()));
  a.ArcLength = 87.75;
  Bookmark b;
  b.Pose.Position = { -3.0, 1e-3, 250.0 };
  b.Pose.Orientation =
    Eigen::Quaterniond(Eigen::AngleAxisd(-2.9, Eigen::Vector3d(0.2, 0.1, -1).normalized()));
  return { a, b };
}

void ExpectSame(const std::vector<Bookmark>& got, const std::vector<Bookmark>& expected)
{
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i)
  {
    EXPECT_EQ(got[i].Note, expected[i].Note);
    EXPECT_EQ(got[i].ArcLength, expected[i].ArcLength);
    EXPECT_EQ(got[i].Pose.Position, expected[i].Pose.Position);
    EXPECT_LT((got[i].Pose.Direction() - expected[i].Pose.Direction()).norm(), 1e-12);
    EXPECT_LT((got[i].Pose.Up() - expected[i].Pose.Up()).norm(), 1e-12);
  }
}

/// The key of the ParameterError that reading `text` throws, and its message.
std::string KeyOfError(const std::string& text, std::string* message = nullptr)
{
  try
  {
    lumen::rendering::BookmarksFromJson(Json::parse(text), "run/bookmarks.json");
  }
  catch (const lumen::ParameterError& e)
  {
    if (message)
    {
      *message = e.what();
    }
    return e.GetParameter();
  }
  return "(no error)";
}

} // namespace

TEST(Bookmarks, JsonAndFileRoundTrip)
{
  const std::vector<Bookmark> bookmarks = SomeBookmarks();
  const Json json = lumen::rendering::BookmarksToJson(bookmarks);
  EXPECT_FALSE(json["bookmarks"][1].contains("arc_length")); // -1: not on a path
  ExpectSame(lumen::rendering::BookmarksFromJson(json, ""), bookmarks);
  // Through its text, as the file has it.
  ExpectSame(lumen::rendering::BookmarksFromJson(Json::parse(json.dump()), ""), bookmarks);

  const auto folder = std::filesystem::temp_directory_path() / "lumen-bookmarks-test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const auto file = lumen::rendering::BookmarksFileFor(folder / "path.vtp");
  EXPECT_EQ(file, folder / "bookmarks.json");
  EXPECT_EQ(
    file.parent_path(), lumen::rendering::KeyframesFileFor(folder / "path.vtp").parent_path());
  lumen::rendering::SaveBookmarks(bookmarks, file);
  ExpectSame(lumen::rendering::LoadBookmarks(file), bookmarks);
  // Nothing but the file is left in the folder (the write was staged and renamed).
  EXPECT_EQ(std::distance(
              std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()),
    1);
  lumen::rendering::SaveBookmarks({}, file);
  EXPECT_TRUE(lumen::rendering::LoadBookmarks(file).empty());
  EXPECT_THROW(lumen::rendering::LoadBookmarks(folder / "missing.json"), lumen::Error);
  std::ofstream(folder / "broken.json") << "{ \"bookmarks\": [";
  EXPECT_THROW(lumen::rendering::LoadBookmarks(folder / "broken.json"), lumen::Error);
  std::filesystem::remove_all(folder);
}

TEST(Bookmarks, StrictReadingNamesTheKey)
{
  const std::string good =
    R"({ "position": [1, 2, 3], "direction": [0, 0, -1], "up": [0, -1, 0] })";
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ )" + good + " ] }"), "(no error)");
  // The up is made orthogonal to the direction and both are normalised.
  const auto read = lumen::rendering::BookmarksFromJson(
    Json::parse(R"({ "bookmarks": [ { "position": [0, 0, 0], "direction": [0, 0, -5],
                     "up": [0, -2, 1] } ] })"),
    "");
  EXPECT_LT((read[0].Pose.Direction() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((read[0].Pose.Up() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_EQ(read[0].ArcLength, -1);
  EXPECT_EQ(read[0].Note, "");

  std::string message;
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ )" + good +
                R"(, { "position": [1, 2, 3], "direction": [0, 0, 1], "up": [0, 1, 0],
                       "colour": "red" } ] })",
              &message),
    "bookmarks[1].colour");
  EXPECT_NE(message.find("run/bookmarks.json"), std::string::npos) << message;
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ { "position": [1, 2], "direction": [0, 0, 1],
                                            "up": [0, 1, 0] } ] })"),
    "bookmarks[0].position");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ { "position": [1, 2, "3"], "direction": [0, 0, 1],
                                            "up": [0, 1, 0] } ] })"),
    "bookmarks[0].position");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ { "position": [1, 2, 3], "up": [0, 1, 0] } ] })"),
    "bookmarks[0].direction");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ { "position": [1, 2, 3], "direction": [0, 0, 0],
                                            "up": [0, 1, 0] } ] })"),
    "bookmarks[0].direction");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ { "position": [1, 2, 3], "direction": [0, 0, 1],
                                            "up": [0, 0, -2] } ] })"),
    "bookmarks[0].up");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ { "position": [1, 2, 3], "direction": [0, 0, 1],
                                            "up": [0, 1, 0], "arc_length": -4 } ] })"),
    "bookmarks[0].arc_length");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ { "position": [1, 2, 3], "direction": [0, 0, 1],
                                            "up": [0, 1, 0], "note": 7 } ] })"),
    "bookmarks[0].note");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [ 5 ] })"), "bookmarks[0]");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": {} })"), "bookmarks");
  EXPECT_EQ(KeyOfError(R"({ "bookmarks": [], "keyframes": [] })"), "keyframes");
  EXPECT_EQ(KeyOfError("[]"), "bookmarks");
}
