// `lumen coverage` as a user runs it: help with an example, the small phantom's walk-through
// (one way <= both ways <= after the unseen patches are visited <= 1), one-line errors for bad
// input and nothing written on failure.
#include "lumenJson.h"
#include "lumenTestSupport.h"

#include <fstream>

using lumen::test::RunLumen;
using lumen::test::ScratchFolder;

namespace
{
/// A legacy VTK polyline through the given points (no point arrays).
void WritePolyline(const std::filesystem::path& file, const std::vector<std::array<double, 3>>& p)
{
  std::ofstream s(file);
  s << "# vtk DataFile Version 3.0\nline\nASCII\nDATASET POLYDATA\nPOINTS " << p.size()
    << " double\n";
  for (const auto& x : p)
  {
    s << x[0] << " " << x[1] << " " << x[2] << "\n";
  }
  s << "LINES 1 " << p.size() + 1 << "\n" << p.size();
  for (size_t i = 0; i < p.size(); ++i)
  {
    s << " " << i;
  }
  s << "\n";
}

/// The small phantom's run, made once for the tests of this file.
const std::filesystem::path& SmallRun()
{
  static const std::filesystem::path folder = []
  {
    const auto path = std::filesystem::temp_directory_path() /
      ("lumen-test-coverage-run-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    const auto r = RunLumen({ "-q", "run", "phantom", "--out", path.string(), "--no-texture" });
    EXPECT_EQ(r.ExitCode, 0) << r.Err;
    return path;
  }();
  return folder;
}

struct RemoveSmallRun : ::testing::Environment
{
  void TearDown() override
  {
    std::error_code ec;
    std::filesystem::remove_all(SmallRun(), ec);
  }
};
const auto* const removeSmallRun = ::testing::AddGlobalTestEnvironment(new RemoveSmallRun);
} // namespace

TEST(CliCoverage, HelpHasAnExample)
{
  const auto r = RunLumen({ "coverage", "--help" });
  EXPECT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Out.find("Example:"), std::string::npos) << r.Out;
  EXPECT_NE(r.Out.find("lumen coverage"), std::string::npos) << r.Out;
  for (const char* flag : { "--fov", "--distance", "--out", "--seen", "--min-patch" })
  {
    EXPECT_NE(r.Out.find(flag), std::string::npos) << flag;
  }
}

TEST(CliCoverage, SmallPhantomFiguresAreOrderedAndTheVisitsReachNinetyNinePercent)
{
  ScratchFolder scratch;
  const std::string surface = (SmallRun() / "surface.vtp").string();
  const std::string path = (SmallRun() / "path.vtp").string();
  const auto out = scratch / "report" / "coverage.json";
  const auto seen = scratch / "seen.vtp";
  const auto r =
    RunLumen({ "-q", "coverage", surface, path, "--out", out.string(), "--seen", seen.string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const lumen::Json j = lumen::Json::parse(r.Out);
  EXPECT_EQ(lumen::ReadJsonFile(out), j);
  for (const char* key : { "area_fraction", "triangle_fraction" })
  {
    const double oneWay = j["one_way"][key];
    const double back = j["back"][key];
    const double both = j["both_ways"][key];
    const double after = j["after_visits"][key];
    EXPECT_GT(oneWay, 0.5) << key;
    EXPECT_LE(oneWay, both) << key;
    EXPECT_LE(back, both) << key;
    EXPECT_LE(both, after) << key;
    EXPECT_LE(after, 1.0) << key;
    EXPECT_GE(after, 0.99) << key;
  }
  EXPECT_GE(j["after_visits"]["patches_visited"].get<int>(), 0);
  EXPECT_EQ(j["parameters"]["fov"], 110.0);
  EXPECT_EQ(j["parameters"]["distance"], 60.0);
  EXPECT_GT(j["path_samples"].get<int>(), 100);
  // A narrower, shorter view sees less one way.
  const auto narrow =
    RunLumen({ "-q", "coverage", surface, path, "--fov", "60", "--distance", "20" });
  ASSERT_EQ(narrow.ExitCode, 0) << narrow.Err;
  EXPECT_LT(lumen::Json::parse(narrow.Out)["one_way"]["area_fraction"].get<double>(),
    j["one_way"]["area_fraction"].get<double>());
  const auto info = RunLumen({ "info", seen.string() });
  ASSERT_EQ(info.ExitCode, 0) << info.Err;
  EXPECT_NE(info.Out.find("Seen"), std::string::npos) << info.Out;
}

TEST(CliCoverage, BadInputIsOneLineAndWritesNothing)
{
  ScratchFolder scratch;
  const std::string surface = (SmallRun() / "surface.vtp").string();
  const std::string path = (SmallRun() / "path.vtp").string();
  const std::string out = (scratch / "out" / "coverage.json").string();
  EXPECT_LUMEN_ERROR(
    RunLumen({ "coverage", (scratch / "missing.vtp").string(), path, "--out", out }), 1,
    "missing.vtp");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "coverage", surface, (scratch / "nopath.vtp").string(), "--out", out }), 1,
    "nopath.vtp");
  WritePolyline(scratch / "outside.vtk", { { 500, 500, 500 }, { 501, 500, 500 } });
  EXPECT_LUMEN_ERROR(
    RunLumen({ "coverage", surface, (scratch / "outside.vtk").string(), "--out", out }), 1,
    "not inside");
  WritePolyline(scratch / "lines.vtk", { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 } });
  EXPECT_LUMEN_ERROR(RunLumen({ "coverage", (scratch / "lines.vtk").string(), path, "--out", out }),
    1, "no triangles");
  EXPECT_LUMEN_ERROR(RunLumen({ "coverage", surface, path, "--fov", "20" }), 2, "--fov");
  EXPECT_LUMEN_ERROR(RunLumen({ "coverage", surface, path, "--fov", "175" }), 2, "--fov");
  EXPECT_LUMEN_ERROR(RunLumen({ "coverage", surface, path, "--distance", "0" }), 2, "--distance");
  EXPECT_LUMEN_ERROR(RunLumen({ "coverage", surface, path, "--distance", "-5" }), 2, "--distance");
  EXPECT_LUMEN_ERROR(RunLumen({ "coverage", surface }), 2, "path");
  EXPECT_LUMEN_ERROR(RunLumen({ "coverage", surface, path, "--out", path }), 2, "--out");
  EXPECT_EQ(lumen::test::CountFiles(scratch / "out"), 0u);
}
