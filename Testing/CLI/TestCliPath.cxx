// `lumen surface`, `lumen path` and `lumen evaluate` as a user runs them: help with an example,
// a path through a tube that evaluate measures against the true axis, one-line errors and
// nothing written on failure.
#include "lumenJson.h"
#include "lumenTestSupport.h"

#include <cmath>
#include <fstream>

using lumen::test::RunLumen;
using lumen::test::ScratchFolder;

namespace
{
/// The triangles of a tube of `rings` rings of `sides` points, written as the VTK legacy
/// POLYGONS section: the rings' quads split in two, and a fan cap at each end to the two points
/// written after the rings (the first end's centre, then the last's).
void WriteTubeTriangles(std::ostream& s, int rings, int sides)
{
  const int triangles = 2 * (rings - 1) * sides + 2 * sides;
  s << "POLYGONS " << triangles << " " << 4 * triangles << "\n";
  for (int i = 0; i + 1 < rings; ++i)
  {
    for (int k = 0; k < sides; ++k)
    {
      const int a = i * sides + k;
      const int b = i * sides + (k + 1) % sides;
      s << "3 " << a << " " << b + sides << " " << b << "\n";
      s << "3 " << a << " " << a + sides << " " << b + sides << "\n";
    }
  }
  for (int k = 0; k < sides; ++k)
  {
    s << "3 " << rings * sides << " " << k << " " << (k + 1) % sides << "\n";
    s << "3 " << rings * sides + 1 << " " << (rings - 1) * sides + (k + 1) % sides << " "
      << (rings - 1) * sides + k << "\n";
  }
}

/// A closed, capped tube of radius `r` along the x axis from 0 to `length`, as a legacy VTK
/// ASCII file (written by hand so the test needs no mesh library).
void WriteTube(const std::filesystem::path& file, double length, double r)
{
  const int rings = 81;
  const int sides = 32;
  std::ofstream s(file);
  s << "# vtk DataFile Version 3.0\ntube\nASCII\nDATASET POLYDATA\n";
  s << "POINTS " << rings * sides + 2 << " double\n";
  for (int i = 0; i < rings; ++i)
  {
    for (int k = 0; k < sides; ++k)
    {
      const double a = 2 * M_PI * k / sides;
      s << length * i / (rings - 1) << " " << r * std::cos(a) << " " << r * std::sin(a) << "\n";
    }
  }
  s << "0 0 0\n" << length << " 0 0\n";
  WriteTubeTriangles(s, rings, sides);
}

/// A float NRRD of 40^3 voxels (1 mm, origin 0) holding f(x, y, z) at each voxel centre.
template <class F>
void WriteFloatVolume(const std::filesystem::path& file, F f)
{
  std::string text = "NRRD0004\ntype: float\ndimension: 3\nspace: left-posterior-superior\n"
                     "sizes: 40 40 40\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                     "endian: little\nencoding: raw\nspace origin: (0,0,0)\n\n";
  for (int k = 0; k < 40; ++k)
  {
    for (int j = 0; j < 40; ++j)
    {
      for (int i = 0; i < 40; ++i)
      {
        lumen::test::PutF32(text, static_cast<float>(f(i, j, k)));
      }
    }
  }
  lumen::test::WriteBytes(file, text);
}

/// Signed distance to a sphere of radius 10 mm at (20, 20, 20): negative inside, as VMTK writes
/// a level set.
double SphereLevelSet(int i, int j, int k)
{
  return std::sqrt((i - 20.0) * (i - 20.0) + (j - 20.0) * (j - 20.0) + (k - 20.0) * (k - 20.0)) -
    10.0;
}

/// The centre line of WriteUTube's tube at arc length `a`: point (x, y, 0), tangent (tx, ty, 0).
void UTubeCentre(double length, double bend, double a, double& x, double& y, double& tx, double& ty)
{
  if (a <= length)
  {
    x = a, y = 0.0, tx = 1.0, ty = 0.0;
  }
  else if (a <= length + M_PI * bend)
  {
    const double phi = (a - length) / bend;
    x = length + bend * std::sin(phi), y = bend - bend * std::cos(phi);
    tx = std::cos(phi), ty = std::sin(phi);
  }
  else
  {
    x = length - (a - length - M_PI * bend), y = 2 * bend, tx = -1.0, ty = 0.0;
  }
}

/// WriteUTube's centre line as a polyline of 1 mm steps.
void WriteUAxis(const std::filesystem::path& file, double length, double bend)
{
  const double total = 2 * length + M_PI * bend;
  const int count = static_cast<int>(std::ceil(total)) + 1;
  std::ofstream s(file);
  s << "# vtk DataFile Version 3.0\nU axis\nASCII\nDATASET POLYDATA\nPOINTS " << count
    << " double\n";
  for (int i = 0; i < count; ++i)
  {
    double x = 0.0, y = 0.0, tx = 0.0, ty = 0.0;
    UTubeCentre(length, bend, total * i / (count - 1), x, y, tx, ty);
    s << x << " " << y << " 0\n";
  }
  s << "LINES 1 " << count + 1 << "\n" << count;
  for (int i = 0; i < count; ++i)
  {
    s << " " << i;
  }
  s << "\n";
}

/// A closed U-shaped tube of radius `r` in the xy plane: a leg along +x at y = 0 from x = 0 to
/// `length`, a half circle of radius `bend` and a leg back along -x at y = 2 * bend, capped at
/// both ends. Every plane across its principal axis (x) cuts both legs.
void WriteUTube(const std::filesystem::path& file, double length, double bend, double r)
{
  const int sides = 24;
  const double total = 2 * length + M_PI * bend;
  const int rings = static_cast<int>(std::ceil(total / 1.5)) + 1;
  std::ofstream s(file);
  s << "# vtk DataFile Version 3.0\nU tube\nASCII\nDATASET POLYDATA\n";
  s << "POINTS " << rings * sides + 2 << " double\n";
  for (int i = 0; i < rings; ++i)
  {
    double x = 0.0, y = 0.0, tx = 0.0, ty = 0.0;
    UTubeCentre(length, bend, total * i / (rings - 1), x, y, tx, ty);
    for (int k = 0; k < sides; ++k)
    {
      // Ring in the plane spanned by z and the in-plane normal (-ty, tx).
      const double a = 2 * M_PI * k / sides;
      s << x - r * std::cos(a) * ty << " " << y + r * std::cos(a) * tx << " " << r * std::sin(a)
        << "\n";
    }
  }
  s << "0 0 0\n0 " << 2 * bend << " 0\n";
  WriteTubeTriangles(s, rings, sides);
}

void WriteAxis(const std::filesystem::path& file, double length)
{
  std::ofstream s(file);
  s << "# vtk DataFile Version 3.0\naxis\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n";
  s << "0 0 0\n" << length / 2 << " 0 0\n" << length << " 0 0\nLINES 1 4\n3 0 1 2\n";
}
} // namespace

TEST(CliPath, EveryCommandHasHelpWithAnExample)
{
  for (const char* command : { "surface", "path", "evaluate" })
  {
    const auto r = RunLumen({ command, "--help" });
    EXPECT_EQ(r.ExitCode, 0) << command << ": " << r.Err;
    EXPECT_NE(r.Out.find("Example:"), std::string::npos) << command << ":\n" << r.Out;
    EXPECT_NE(r.Out.find(std::string("lumen ") + command), std::string::npos) << r.Out;
  }
}

TEST(CliPath, PathThroughATubeFollowsItsAxisAndEvaluateSaysSo)
{
  ScratchFolder scratch;
  WriteTube(scratch / "tube.vtk", 100.0, 8.0);
  WriteAxis(scratch / "axis.vtk", 100.0);
  const auto r = RunLumen(
    { "path", (scratch / "tube.vtk").string(), "--out", (scratch / "out" / "path.vtp").string(),
      "--start", "6,0.5,0", "--end", "94,0,-0.5", "--spacing", "2" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "path.vtp"));
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "path-centroids.vtp"));
  const auto report = lumen::ReadJsonFile(scratch / "out" / "path-path.json");
  EXPECT_GT(report["centroids"].get<int>(), 30);
  EXPECT_EQ(report["parameters"]["planes"], "adaptive");

  const auto e =
    RunLumen({ "evaluate", "--path", (scratch / "out" / "path.vtp").string(), "--truth-centerline",
      (scratch / "axis.vtk").string(), "--mesh", (scratch / "tube.vtk").string() });
  ASSERT_EQ(e.ExitCode, 0) << e.Err;
  const auto j = lumen::Json::parse(e.Out);
  EXPECT_LT(j["mean_distance"].get<double>(), 0.2);
  EXPECT_LT(j["max_distance"].get<double>(), 0.8);
  EXPECT_EQ(j["inside_fraction"].get<double>(), 1.0);
  EXPECT_GT(j["minimum_clearance"].get<double>(), 0.3 * 8.0);
  EXPECT_GT(j["coverage"].get<double>(), 0.85);
}

TEST(CliPath, PathThroughAnStlTubeWorksAsThroughItsVtk)
{
  // STL stores three corners per triangle; read as they are, the tube is all holes and no plane
  // cuts a closed section.
  ScratchFolder scratch;
  WriteTube(scratch / "tube.vtk", 100.0, 8.0);
  const std::string stl = (scratch / "tube.stl").string();
  ASSERT_EQ(RunLumen({ "-q", "convert", (scratch / "tube.vtk").string(), stl }).ExitCode, 0);
  const auto info = RunLumen({ "info", "--json", stl });
  ASSERT_EQ(info.ExitCode, 0) << info.Err;
  EXPECT_EQ(lumen::Json::parse(info.Out)["points"].get<int>(), 81 * 32 + 2);
  EXPECT_NE(info.Err.find("merged"), std::string::npos) << info.Err;
  const auto r = RunLumen({ "-q", "path", stl, "--out", (scratch / "stl.vtp").string(), "--start",
    "6,0.5,0", "--end", "94,0,-0.5", "--spacing", "2" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  const auto report = lumen::ReadJsonFile(scratch / "stl-path.json");
  EXPECT_GT(report["centroids"].get<int>(), 30);
  WriteAxis(scratch / "axis.vtk", 100.0);
  const auto e = RunLumen({ "evaluate", "--path", (scratch / "stl.vtp").string(),
    "--truth-centerline", (scratch / "axis.vtk").string(), "--mesh", stl });
  ASSERT_EQ(e.ExitCode, 0) << e.Err;
  const auto j = lumen::Json::parse(e.Out);
  EXPECT_LT(j["mean_distance"].get<double>(), 0.2);
  EXPECT_EQ(j["inside_fraction"].get<double>(), 1.0);
}

TEST(CliPath, SurfaceOfALevelSetReadAsAMaskIsTheZeroCrossingWithAWarning)
{
  ScratchFolder scratch;
  const std::string levelSet = (scratch / "levelset.nrrd").string();
  WriteFloatVolume(levelSet, SphereLevelSet);
  const double sphereArea = 4.0 * M_PI * 100.0;

  // No flag: found to be a level set, said so naming --levelset, and the sphere comes out.
  const auto found = RunLumen({ "surface", levelSet, "--out", (scratch / "found.vtp").string() });
  ASSERT_EQ(found.ExitCode, 0) << found.Err;
  EXPECT_NE(found.Err.find("looks like a level set"), std::string::npos) << found.Err;
  EXPECT_NE(found.Err.find("--levelset"), std::string::npos) << found.Err;
  const auto report = lumen::ReadJsonFile(scratch / "found-quality.json");
  EXPECT_EQ(report["parameters"]["input"], "levelset");
  EXPECT_NEAR(report["surface"]["area"].get<double>(), sphereArea, 0.05 * sphereArea);

  // --levelset: the same surface, no warning.
  const auto given =
    RunLumen({ "surface", levelSet, "--levelset", "--out", (scratch / "given.vtp").string() });
  ASSERT_EQ(given.ExitCode, 0) << given.Err;
  EXPECT_EQ(given.Err.find("looks like a level set"), std::string::npos) << given.Err;
  EXPECT_NEAR(lumen::ReadJsonFile(scratch / "given-quality.json")["surface"]["area"].get<double>(),
    report["surface"]["area"].get<double>(), 1e-6);

  // --mask forces a mask: the > 0 part, the box around the sphere (and its inside wall).
  const auto forced =
    RunLumen({ "surface", levelSet, "--mask", "--out", (scratch / "forced.vtp").string() });
  ASSERT_EQ(forced.ExitCode, 0) << forced.Err;
  EXPECT_GT(lumen::ReadJsonFile(scratch / "forced-quality.json")["surface"]["area"].get<double>(),
    4.0 * sphereArea);
  EXPECT_LUMEN_ERROR(RunLumen({ "surface", levelSet, "--mask", "--levelset", "--out",
                       (scratch / "x.vtp").string() }),
    2, "--mask");

  // A float mask (1 inside, 0 outside) and a float image mostly < 0 are masks: no warning.
  const std::string mask = (scratch / "mask.nrrd").string();
  WriteFloatVolume(
    mask, [](int i, int j, int k) { return SphereLevelSet(i, j, k) < 0 ? 1.0 : 0.0; });
  const auto asMask = RunLumen({ "surface", mask, "--out", (scratch / "mask.vtp").string() });
  ASSERT_EQ(asMask.ExitCode, 0) << asMask.Err;
  EXPECT_EQ(asMask.Err.find("level set"), std::string::npos) << asMask.Err;
  EXPECT_EQ(lumen::ReadJsonFile(scratch / "mask-quality.json")["parameters"]["input"], "mask");
}

TEST(CliPath, BadInputIsOneLineAndWritesNothing)
{
  ScratchFolder scratch;
  WriteTube(scratch / "tube.vtk", 60.0, 5.0);
  const std::string tube = (scratch / "tube.vtk").string();
  const std::string out = (scratch / "out" / "path.vtp").string();
  EXPECT_LUMEN_ERROR(
    RunLumen({ "path", (scratch / "missing.vtp").string(), "--out", out }), 1, "missing.vtp");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "path", tube, "--out", out, "--planes", "diagonal" }), 2, "--planes");
  // --quiet: progress lines would precede the error line.
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "path", tube, "--out", out, "--start", "0,20,0" }), 1, "start point");
  EXPECT_LUMEN_ERROR(RunLumen({ "path", tube, "--out", out, "--start", "1,2" }), 2, "--start");
  EXPECT_LUMEN_ERROR(RunLumen({ "path", tube, "--out", out, "--degree", "9" }), 2, "--degree");
  // A parameter is named by the flag that set it, or by its key (and file) when --config did.
  EXPECT_LUMEN_ERROR(RunLumen({ "path", tube, "--out", out, "--spacing", "-1" }), 2,
    "--spacing: must be in [0.01, 1000] mm");
  const std::string config = (scratch / "run.json").string();
  lumen::test::WriteBytes(config, R"({"source": "phantom", "path": {"plane_spacing": -1}})");
  const auto fromFile = RunLumen({ "path", tube, "--out", out, "--config", config });
  EXPECT_LUMEN_ERROR(fromFile, 2, "run.json: path: plane_spacing: must be in [0.01, 1000] mm");
  EXPECT_EQ(fromFile.Err.find("--spacing"), std::string::npos) << fromFile.Err;
  EXPECT_LUMEN_ERROR(
    RunLumen({ "path", tube, "--out", (scratch / "path.stl").string() }), 2, "--out");
  EXPECT_EQ(lumen::test::CountFiles(scratch / "out"), 0u);
  EXPECT_LUMEN_ERROR(RunLumen({ "evaluate", "--path", tube }), 2, "--truth-centerline");
  EXPECT_LUMEN_ERROR(RunLumen({ "evaluate" }), 2, "--path");
  EXPECT_LUMEN_ERROR(RunLumen({ "surface", (scratch / "none.nrrd").string(), "--out",
                       (scratch / "s.vtp").string() }),
    1, "none.nrrd");
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 2u); // tube.vtk and run.json
}

TEST(CliPath, AxisPlanesThroughAUTubeLeaveTheLumenAnErrorUnlessAllowed)
{
  ScratchFolder scratch;
  WriteUTube(scratch / "u.vtk", 80.0, 15.0, 5.0);
  WriteUAxis(scratch / "u-axis.vtk", 80.0, 15.0);
  const std::string axis = (scratch / "u-axis.vtk").string();
  const std::string tube = (scratch / "u.vtk").string();
  const std::string out = (scratch / "out" / "axis.vtp").string();
  // Each axis plane cuts both legs: the centroid falls between them, outside the lumen.
  EXPECT_LUMEN_ERROR(
    RunLumen({ "-q", "path", tube, "--out", out, "--planes", "axis", "--spacing", "4" }), 1,
    "leaves the lumen");
  EXPECT_EQ(lumen::test::CountFiles(scratch / "out"), 0u);

  const auto r = RunLumen(
    { "path", tube, "--out", out, "--planes", "axis", "--spacing", "4", "--allow-outside" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_NE(r.Err.find("leaves the lumen"), std::string::npos) << r.Err;
  const auto report = lumen::ReadJsonFile(scratch / "out" / "axis-path.json");
  EXPECT_EQ(report["parameters"]["planes"], "axis");
  EXPECT_GE(report["centroids"].get<int>(), 15);
  EXPECT_FALSE(report["warnings"].empty());
  const auto e =
    RunLumen({ "evaluate", "--path", out, "--truth-centerline", axis, "--mesh", tube });
  ASSERT_EQ(e.ExitCode, 0) << e.Err;
  const auto j = lumen::Json::parse(e.Out);
  EXPECT_GT(j["samples"].get<int>(), 40);
  EXPECT_LT(j["inside_fraction"].get<double>(), 0.5);
  EXPECT_LT(j["minimum_clearance"].get<double>(), -3.0);

  // The adaptive planes follow the bend and stay inside.
  const std::string adaptive = (scratch / "out" / "adaptive.vtp").string();
  const auto a = RunLumen({ "-q", "path", tube, "--out", adaptive, "--start", "3,0,0", "--end",
    "40,30,0", "--spacing", "2" });
  ASSERT_EQ(a.ExitCode, 0) << a.Err;
  const auto ea =
    RunLumen({ "evaluate", "--path", adaptive, "--truth-centerline", axis, "--mesh", tube });
  ASSERT_EQ(ea.ExitCode, 0) << ea.Err;
  const auto ja = lumen::Json::parse(ea.Out);
  EXPECT_EQ(ja["inside_fraction"].get<double>(), 1.0);
  EXPECT_LT(ja["mean_distance"].get<double>(), 1.0);
  EXPECT_LT(j["coverage"].get<double>(), ja["coverage"].get<double>());
}
