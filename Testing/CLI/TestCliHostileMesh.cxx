// Meshes with defects handed to `lumen path` and `lumen texture` (the README's table of bad
// inputs): NaN or infinite points are one "lumen: error:" line naming the file and the count;
// duplicate and zero-area triangles are removed with a warning that counts them, and the result
// is written; non-manifold edges are counted in a warning. The meshes are a capped tube made
// here with VTK and then damaged.
#include "lumenJson.h"
#include "lumenTestSupport.h"

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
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

/// A closed tube of radius 6 along x from 0 to 80: rings of quads split in two, a fan cap at each
/// end.
vtkSmartPointer<vtkPolyData> Tube()
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int i = 0; i < Rings; ++i)
  {
    for (int k = 0; k < Sides; ++k)
    {
      const double a = 2 * M_PI * k / Sides;
      points->InsertNextPoint(Length * i / (Rings - 1), Radius * std::cos(a), Radius * std::sin(a));
    }
  }
  const vtkIdType first = points->InsertNextPoint(0, 0, 0);
  const vtkIdType last = points->InsertNextPoint(Length, 0, 0);
  vtkNew<vtkCellArray> polys;
  for (int i = 0; i + 1 < Rings; ++i)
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
    polys->InsertNextCell({ last, Id(Rings - 1, k + 1), Id(Rings - 1, k) });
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
