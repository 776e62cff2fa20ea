// Meshes with defects handed to `lumen path` and `lumen texture` (the README's table of bad
// inputs): NaN or infinite points are one "lumen: error:" line naming the file and the count;
// duplicate and zero-area triangles are removed with a warning that counts them, and the result
// is written; non-manifold edges are counted in a warning. The meshes are a capped tube made
// here with VTK and then damaged.
#include "lumenJson.h"
#include "lumenTestSupport.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <limits>

using lumen::test::CountFiles;
using lumen::test::RunLumen;
using lumen::test::ScratchFolder;

namespace
{
constexpr int Rings = 41;
constexpr int Sides = 24;
constexpr double Length = 80.0;
constexpr double Radius = 6.0;

/// Point k of ring i of the tube along x.
vtkIdType Id(int i, int k)
{
  return i * Sides + (k % Sides);
}

/// A closed tube of radius 6 along x from 0 to 80 (with `rings` rings, to 2 mm per ring): rings of
/// quads split in two, a fan cap at each end.
vtkSmartPointer<vtkPolyData> Tube(int rings = Rings)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const double length = Length * (rings - 1) / (Rings - 1);
  for (int i = 0; i < rings; ++i)
  {
    for (int k = 0; k < Sides; ++k)
    {
      const double a = 2 * M_PI * k / Sides;
      points->InsertNextPoint(length * i / (rings - 1), Radius * std::cos(a), Radius * std::sin(a));
    }
  }
  const vtkIdType first = points->InsertNextPoint(0, 0, 0);
  const vtkIdType last = points->InsertNextPoint(length, 0, 0);
  vtkNew<vtkCellArray> polys;
  for (int i = 0; i + 1 < rings; ++i)
  {
    for (int k = 0; k < Sides; ++k)
    {
      polys->InsertNextCell({ Id(i, k), Id(i + 1, k + 1), Id(i, k + 1) });
      polys->InsertNextCell({ Id(i, k), Id(i + 1, k), Id(i + 1, k + 1) });
    }
  }
  for (int k = 0; k < Sides; ++k)
  {
    polys->InsertNextCell({ first, Id(0, k), Id(0, k + 1) });
    polys->InsertNextCell({ last, Id(rings - 1, k + 1), Id(rings - 1, k) });
  }
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  return mesh;
}

std::string Write(vtkPolyData* mesh, const std::filesystem::path& file)
{
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(mesh);
  writer->SetFileName(file.string().c_str());
  EXPECT_EQ(writer->Write(), 1) << file;
  return file.string();
}

lumen::test::RunResult Path(const std::string& mesh, const std::filesystem::path& out)
{
  return RunLumen({ "path", mesh, "--out", out.string(), "--start", "5,0.5,0", "--end", "75,0,-0.5",
    "--spacing", "2" });
}

lumen::test::RunResult Texture(const std::string& mesh, const std::filesystem::path& out)
{
  return RunLumen({ "texture", mesh, "--out", out.string(), "--patch-size", "8", "--texels-per-mm",
    "8", "--size", "128" });
}

size_t CountOf(const std::string& text, const std::string& needle)
{
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1))
  {
    ++n;
  }
  return n;
}
} // namespace

TEST(CliHostileMesh, TheCleanTubeHasAPathAndATextureWithoutMeshWarnings)
{
  ScratchFolder scratch;
  const std::string tube = Write(Tube(), scratch / "tube.vtp");
  const auto path = Path(tube, scratch / "out" / "path.vtp");
  ASSERT_EQ(path.ExitCode, 0) << path.Err;
  EXPECT_EQ(path.Err.find("warning"), std::string::npos) << path.Err;
  const auto texture = Texture(tube, scratch / "out" / "textured.vtp");
  ASSERT_EQ(texture.ExitCode, 0) << texture.Err;
  EXPECT_EQ(texture.Err.find("warning"), std::string::npos) << texture.Err;
}

TEST(CliHostileMesh, NaNAndInfinitePointsAreRefusedWithTheirCount)
{
  ScratchFolder scratch;
  vtkSmartPointer<vtkPolyData> nan = Tube();
  const double q = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 12; ++k)
  {
    nan->GetPoints()->SetPoint(Id(20, k), 40.0, q, 0.0);
  }
  const std::string nanFile = Write(nan, scratch / "nan.vtp");
  vtkSmartPointer<vtkPolyData> inf = Tube();
  const double i = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
  {
    inf->GetPoints()->SetPoint(Id(10, k), -i, 0.0, 0.0);
  }
  inf->GetPoints()->SetPoint(Id(11, 0), q, 0.0, 0.0);
  const std::string infFile = Write(inf, scratch / "inf.vtp");

  EXPECT_LUMEN_ERROR(Path(nanFile, scratch / "out" / "p.vtp"), 1, "nan.vtp: 12 points are NaN");
  EXPECT_LUMEN_ERROR(Texture(nanFile, scratch / "out" / "t.vtp"), 1, "nan.vtp: 12 points are NaN");
  EXPECT_LUMEN_ERROR(Path(infFile, scratch / "out" / "p.vtp"), 1,
    "inf.vtp: 1 point is NaN and 3 points are infinite");
  EXPECT_LUMEN_ERROR(Texture(infFile, scratch / "out" / "t.vtp"), 1, "3 points are infinite");
  EXPECT_FALSE(std::filesystem::exists(scratch / "out"));
  EXPECT_EQ(CountFiles(scratch.path()), 2u);
}

TEST(CliHostileMesh, DuplicateAndZeroAreaTrianglesAreRemovedWithAWarning)
{
  ScratchFolder scratch;
  vtkSmartPointer<vtkPolyData> mesh = Tube();
  vtkCellArray* polys = mesh->GetPolys();
  for (int k = 0; k < 7; ++k)
  {
    // The same three points as a wall triangle, in another order.
    polys->InsertNextCell({ Id(5 + k, k + 1), Id(5 + k, k), Id(6 + k, k + 1) });
  }
  // Zero area: a repeated point (twice), and three points of a straight line along the wall.
  polys->InsertNextCell({ Id(3, 0), Id(3, 0), Id(4, 0) });
  polys->InsertNextCell({ Id(30, 2), Id(31, 3), Id(30, 2) });
  for (int k = 0; k < 3; ++k)
  {
    polys->InsertNextCell({ Id(15, 4 * k), Id(16, 4 * k), Id(17, 4 * k) });
  }
  const std::string file = Write(mesh, scratch / "dirty.vtp");

  const auto path = Path(file, scratch / "out" / "path.vtp");
  ASSERT_EQ(path.ExitCode, 0) << path.Err;
  EXPECT_EQ(CountOf(path.Err, "dirty.vtp: removed 7 duplicate triangles"), 1u) << path.Err;
  EXPECT_EQ(CountOf(path.Err, "dirty.vtp: removed 5 zero-area triangles"), 1u) << path.Err;
  EXPECT_EQ(path.Err.find("non-manifold"), std::string::npos) << path.Err;
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "path.vtp"));
  const auto report = lumen::ReadJsonFile(scratch / "out" / "path-path.json");
  EXPECT_NE(report["warnings"].dump().find("removed 7 duplicate triangles"), std::string::npos);

  const auto texture = Texture(file, scratch / "out" / "textured.vtp");
  ASSERT_EQ(texture.ExitCode, 0) << texture.Err;
  EXPECT_EQ(CountOf(texture.Err, "dirty.vtp: removed 7 duplicate triangles"), 1u) << texture.Err;
  EXPECT_EQ(CountOf(texture.Err, "dirty.vtp: removed 5 zero-area triangles"), 1u) << texture.Err;
  // The summary (on standard error, with the progress) counts the triangles kept.
  EXPECT_NE(
    texture.Err.find("triangles: " + std::to_string(2 * Sides * Rings) + " in"), std::string::npos)
    << texture.Err;
}

TEST(CliHostileMesh, NonManifoldEdgesAreCountedAndNamed)
{
  ScratchFolder scratch;
  vtkSmartPointer<vtkPolyData> mesh = Tube();
  // Four fins: a third triangle on a wall edge, its tip outside the tube.
  for (int f = 0; f < 4; ++f)
  {
    const int i = 8 + 7 * f;
    const vtkIdType tip = mesh->GetPoints()->InsertNextPoint(Length * i / (Rings - 1), 0.0, 9.0);
    mesh->GetPolys()->InsertNextCell({ Id(i, 0), Id(i + 1, 0), tip });
  }
  const std::string file = Write(mesh, scratch / "fins.vtp");
  // The warning names the mesh file as given on the command line.
  const std::string defect = file +
    ": 4 edges are non-manifold (three or more triangles on one "
    "edge";
  // Either a result with the warning, or an error that names the defect before anything else.
  const auto expect = [&](const lumen::test::RunResult& r, const std::filesystem::path& out)
  {
    EXPECT_NE(r.Err.find("lumen: warning: " + defect), std::string::npos) << r.Err;
    if (r.ExitCode == 0)
    {
      EXPECT_TRUE(std::filesystem::exists(out)) << r.Err;
    }
    else
    {
      EXPECT_EQ(r.ExitCode, 1) << r.Err;
      EXPECT_NE(r.Err.find("lumen: error: " + defect), std::string::npos) << r.Err;
      EXPECT_FALSE(std::filesystem::exists(out));
    }
  };
  expect(Path(file, scratch / "out" / "path.vtp"), scratch / "out" / "path.vtp");
  expect(Texture(file, scratch / "out" / "textured.vtp"), scratch / "out" / "textured.vtp");
}

namespace
{
/// The tube and a shorter one (21 rings, 40 mm) beside it, 30 mm along y.
vtkSmartPointer<vtkPolyData> TwoTubes()
{
  vtkSmartPointer<vtkPolyData> mesh = Tube();
  vtkSmartPointer<vtkPolyData> second = Tube(21);
  const vtkIdType offset = mesh->GetNumberOfPoints();
  for (vtkIdType i = 0; i < second->GetNumberOfPoints(); ++i)
  {
    double p[3];
    second->GetPoint(i, p);
    mesh->GetPoints()->InsertNextPoint(p[0], p[1] + 30.0, p[2]);
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < second->GetNumberOfPolys(); ++c)
  {
    second->GetPolys()->GetCellAtId(c, ids);
    mesh->GetPolys()->InsertNextCell(
      { ids->GetId(0) + offset, ids->GetId(1) + offset, ids->GetId(2) + offset });
  }
  return mesh;
}

/// The y range of the points of a path file.
std::pair<double, double> YRange(const std::filesystem::path& file)
{
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.string().c_str());
  reader->Update();
  double b[6];
  reader->GetOutput()->GetBounds(b);
  EXPECT_GT(reader->GetOutput()->GetNumberOfPoints(), 10) << file;
  return { b[2], b[3] };
}
} // namespace

TEST(CliHostileMesh, SeveralComponentsAreNamedAndThePathRunsInTheStartsOne)
{
  ScratchFolder scratch;
  const std::string file = Write(TwoTubes(), scratch / "two.vtp");
  const std::string named = file +
    ": 2 components (largest first: " + std::to_string(2 * Sides * Rings) +
    " triangles in [0.0, 80.0] x [-6.0, 6.0] x [-6.0, 6.0] mm; " + std::to_string(2 * Sides * 21) +
    " triangles in [0.0, 40.0] x [24.0, 36.0] x [-6.0, 6.0] mm)";
  // Default ends: the largest component.
  const auto largest =
    RunLumen({ "path", file, "--out", (scratch / "a" / "path.vtp").string(), "--spacing", "2" });
  ASSERT_EQ(largest.ExitCode, 0) << largest.Err;
  EXPECT_EQ(CountOf(largest.Err, "lumen: warning: " + named + "\n"), 1u) << largest.Err;
  EXPECT_NE(largest.Err.find("lumen: warning: path: the mesh has 2 components; the path runs in "
                             "the largest (no start or end was given): component 1 of 2"),
    std::string::npos)
    << largest.Err;
  const auto [y0, y1] = YRange(scratch / "a" / "path.vtp");
  EXPECT_GT(y0, -6.0);
  EXPECT_LT(y1, 6.0);
  const auto report = lumen::ReadJsonFile(scratch / "a" / "path-path.json");
  EXPECT_NE(report["warnings"].dump().find("the path runs in the largest"), std::string::npos);

  // A start in the smaller tube: the path runs there.
  const auto small = RunLumen({ "path", file, "--out", (scratch / "b" / "path.vtp").string(),
    "--spacing", "2", "--start", "3,30.5,0" });
  ASSERT_EQ(small.ExitCode, 0) << small.Err;
  EXPECT_NE(small.Err.find("the path runs in the one that holds the start point (3.00, 30.50, "
                           "0.00): component 2 of 2 by size, " +
              std::to_string(2 * Sides * 21) + " triangles"),
    std::string::npos)
    << small.Err;
  const auto [s0, s1] = YRange(scratch / "b" / "path.vtp");
  EXPECT_GT(s0, 24.0);
  EXPECT_LT(s1, 36.0);

  // A start and an end in different tubes: one error naming both, nothing written.
  // (after the components' warning).
  const auto apart = RunLumen({ "path", file, "--out", (scratch / "c" / "path.vtp").string(),
    "--start", "3,30.5,0", "--end", "75,0,0" });
  EXPECT_EQ(apart.ExitCode, 1) << apart.Err;
  EXPECT_EQ(CountOf(apart.Err, "lumen: error: "), 1u) << apart.Err;
  EXPECT_NE(apart.Err.find("lumen: error: " + file +
              ": path: the start point (3.00, 30.50, 0.00) is in component 2 of 2"),
    std::string::npos)
    << apart.Err;
  EXPECT_NE(apart.Err.find("; a path cannot join separate pieces of the mesh\n"), std::string::npos)
    << apart.Err;
  EXPECT_FALSE(std::filesystem::exists(scratch / "c"));

  // Every command that reads a surface names the components once.
  const auto info = RunLumen({ "info", file });
  ASSERT_EQ(info.ExitCode, 0) << info.Err;
  EXPECT_EQ(CountOf(info.Err, named), 1u) << info.Err;
  const auto texture = Texture(file, scratch / "t" / "textured.vtp");
  EXPECT_EQ(CountOf(texture.Err, named), 1u) << texture.Err;
}

TEST(CliHostileMesh, AHoleAndAFlippedTriangleAreNamedAndThePathStillRuns)
{
  ScratchFolder scratch;
  vtkSmartPointer<vtkPolyData> holed = Tube();
  vtkSmartPointer<vtkPolyData> flipped = Tube();
  vtkNew<vtkCellArray> kept;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < holed->GetNumberOfPolys(); ++c)
  {
    holed->GetPolys()->GetCellAtId(c, ids);
    if (c != 960 && c != 961) // the two halves of one quad of the wall: a hole of four edges
    {
      kept->InsertNextCell(ids);
    }
  }
  holed->SetPolys(kept);
  flipped->GetPolys()->GetCellAtId(500, ids);
  flipped->GetPolys()->ReplaceCellAtId(500, { ids->GetId(0), ids->GetId(2), ids->GetId(1) });
  const std::string holeFile = Write(holed, scratch / "hole.vtp");
  const std::string flipFile = Write(flipped, scratch / "flip.vtp");

  const auto hole = Path(holeFile, scratch / "out" / "hole-path.vtp");
  EXPECT_EQ(hole.ExitCode, 0) << hole.Err;
  EXPECT_EQ(CountOf(hole.Err,
              "lumen: warning: " + holeFile +
                ": 1 hole (a boundary loop of 4 "
                "edges)\n"),
    1u)
    << hole.Err;
  const auto flip = Path(flipFile, scratch / "out" / "flip-path.vtp");
  EXPECT_EQ(flip.ExitCode, 0) << flip.Err;
  EXPECT_EQ(CountOf(flip.Err,
              "lumen: warning: " + flipFile +
                ": 3 edges where neighbouring triangles are wound inconsistently"),
    1u)
    << flip.Err;
  EXPECT_EQ(flip.Err.find("hole"), std::string::npos) << flip.Err;
  EXPECT_TRUE(std::filesystem::exists(scratch / "out" / "flip-path.vtp"));
}
