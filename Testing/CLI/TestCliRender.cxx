// lumen render as a user runs it: every view of a run as a PNG, the walk-through as a video,
// `lumen run`'s own view pictures, and one-line errors that write nothing.
#include "lumenTestSupport.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
using lumen::test::RunLumen;
using lumen::test::ScratchFolder;

namespace
{

bool IsPng(const fs::path& path)
{
  return fs::exists(path) && lumen::test::ReadFileText(path).rfind("\x89PNG", 0) == 0;
}

/// The small phantom's run, once for the tests (its view pictures included).
const fs::path& RunFolder()
{
  static const fs::path folder = []
  {
    const fs::path f =
      fs::temp_directory_path() / ("lumen-render-run-" + std::to_string(::getpid()));
    fs::remove_all(f);
    const auto run = RunLumen({ "-q", "run", "phantom", "--out", f.string() });
    EXPECT_EQ(run.ExitCode, 0) << run.Err;
    return f;
  }();
  return folder;
}

/// A legacy VTK file of an open tube: 8 sides, 4 rings, no caps.
std::string OpenTube()
{
  std::string text =
    "# vtk DataFile Version 3.0\nopen tube\nASCII\nDATASET POLYDATA\nPOINTS 32 double\n";
  for (int ring = 0; ring < 4; ++ring)
  {
    for (int side = 0; side < 8; ++side)
    {
      const double a = 2.0 * M_PI * side / 8;
      text += std::to_string(10.0 * std::cos(a)) + " " + std::to_string(10.0 * std::sin(a)) + " " +
        std::to_string(10.0 * ring) + "\n";
    }
  }
  text += "POLYGONS 48 192\n";
  for (int ring = 0; ring < 3; ++ring)
  {
    for (int side = 0; side < 8; ++side)
    {
      const int a = ring * 8 + side, b = ring * 8 + (side + 1) % 8;
      text +=
        "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + 8) + "\n";
      text +=
        "3 " + std::to_string(a) + " " + std::to_string(b + 8) + " " + std::to_string(a + 8) + "\n";
    }
  }
  return text;
}

} // namespace

TEST(CliRender, RunWritesItsViewPictures)
{
  for (const char* name :
    { "view-model.png", "view-external.png", "view-internal.png", "view-unfolded.png" })
  {
    EXPECT_TRUE(IsPng(RunFolder() / name)) << name;
  }
  const auto coverage =
    nlohmann::json::parse(lumen::test::ReadFileText(RunFolder() / "coverage.json"));
  const double oneWay = coverage["one_way"]["area_fraction"].get<double>();
  const double both = coverage["both_ways"]["area_fraction"].get<double>();
  const double after = coverage["after_visits"]["area_fraction"].get<double>();
  EXPECT_GT(oneWay, 0.5);
  EXPECT_LE(oneWay, both);
  EXPECT_LE(both, after);
  EXPECT_GE(after, 0.99);
}

TEST(CliRender, EveryViewOfARunAsAPicture)
{
  ScratchFolder scratch;
  for (const char* view : { "model", "external", "internal", "walk", "unfolded" })
  {
    const fs::path out = scratch / (std::string(view) + ".png");
    const auto r = RunLumen({ "-q", "render", "--run", RunFolder().string(), "--view", view,
      "--at-fraction", "0.2", "--size", "200x150", "--out", out.string() });
    EXPECT_EQ(r.ExitCode, 0) << view << ": " << r.Err;
    EXPECT_TRUE(IsPng(out)) << view;
  }
  // The files named one by one render the same view as the run folder.
  const fs::path named = scratch / "named.png";
  const auto r =
    RunLumen({ "-q", "render", (RunFolder() / "surface-textured.vtp").string(), "--texture",
      (RunFolder() / "surface-texture.png").string(), "--path", (RunFolder() / "path.vtp").string(),
      "--view", "internal", "--at", "50", "--size", "200x150", "--out", named.string() });
  EXPECT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_TRUE(IsPng(named));
}

TEST(CliRender, WalkThroughVideo)
{
  ScratchFolder scratch;
  const fs::path out = scratch / "walk.ogv";
  const auto r = RunLumen({ "-q", "render", "--run", RunFolder().string(), "--video", out.string(),
    "--frames", "20", "--size", "160x120" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_EQ(lumen::test::ReadFileText(out).rfind("OggS", 0), 0u);
}

TEST(CliRender, BadInputIsOneLineAndWritesNothing)
{
  ScratchFolder scratch;
  const std::string run = RunFolder().string();
  const std::string out = (scratch / "out" / "shot.png").string();
  EXPECT_LUMEN_ERROR(
    RunLumen({ "render", "--run", run, "--view", "walk", "--at", "100000", "--out", out }), 2,
    "--at:");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "render", "--run", run, "--size", "0x100", "--out", out }), 2, "--size");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "render", "--run", run, "--size", "100000x100", "--out", out }), 2, "--size");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "render", "--run", run, "--view", "sideways", "--out", out }), 2, "--view");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "render", "--run", run, "--out", (scratch / "shot.jpg").string() }), 2, "--out");
  EXPECT_LUMEN_ERROR(RunLumen({ "render", (fs::path(run) / "surface-textured.vtp").string(),
                       "--texture", (scratch / "missing.png").string(), "--out", out }),
    1, "missing.png");
  // A path that belongs to another mesh: a tube far from this surface.
  EXPECT_LUMEN_ERROR(
    RunLumen({ "render", (fs::path(run) / "surface.vtp").string(), "--path",
      (fs::path(run) / "truth-centerline.vtp").string(), "--view", "walk", "--out", out }),
    1, "path");
  // An open tube (no caps) cannot be seen from inside; from outside it is a warning.
  const std::string open = (scratch / "open.vtk").string();
  lumen::test::WriteBytes(open, OpenTube());
  EXPECT_LUMEN_ERROR(
    RunLumen({ "render", open, "--view", "internal", "--out", out }), 1, "boundary edges");
  const auto outside = RunLumen({ "render", open, "--view", "model", "--size", "64x48", "--out",
    (scratch / "open.png").string() });
  EXPECT_EQ(outside.ExitCode, 0) << outside.Err;
  EXPECT_NE(outside.Err.find("is open"), std::string::npos) << outside.Err;
  fs::remove(scratch / "open.png");
  EXPECT_LUMEN_ERROR(RunLumen({ "render", "--run", run, "--video", (scratch / "v.ogv").string(),
                       "--size", "161x120" }),
    2, "--size");
  EXPECT_FALSE(fs::exists(scratch / "out"));
  EXPECT_FALSE(fs::exists(scratch / "v.ogv"));
}

TEST(CliRender, WithoutADisplayItSaysSo)
{
  ScratchFolder scratch;
  const std::string run = RunFolder().string();
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  ::unsetenv("DISPLAY");
  const auto r = RunLumen({ "render", "--run", run, "--out", (scratch / "shot.png").string() });
  const auto noViews =
    RunLumen({ "run", "phantom", "--no-texture", "--out", (scratch / "run").string() });
  if (display)
  {
    ::setenv("DISPLAY", saved.c_str(), 1);
  }
  EXPECT_LUMEN_ERROR(r, 1, "DISPLAY");
  EXPECT_FALSE(fs::exists(scratch / "shot.png"));
  EXPECT_EQ(noViews.ExitCode, 0) << noViews.Err;
  EXPECT_NE(noViews.Err.find("no view pictures"), std::string::npos) << noViews.Err;
  EXPECT_TRUE(fs::exists(scratch / "run" / "path.vtp"));
  EXPECT_FALSE(fs::exists(scratch / "run" / "view-model.png"));
}
