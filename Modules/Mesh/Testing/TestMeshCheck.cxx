// CheckSurfaceMesh: NaN and infinite points refused with their count, duplicate and zero-area
// triangles removed and counted (their cell data following the cells kept), non-manifold edges
// counted, a clean mesh returned as it is.
#include "lumenError.h"
#include "lumenMeshCheck.h"
#include "lumenTestMeshes.h"

#include <vtkCellData.h>
#include <vtkIntArray.h>

#include <gtest/gtest.h>

#include <limits>

using lumen::mesh::CheckSurfaceMesh;
using lumen::mesh::MeshCheckReport;

namespace
{
/// A square pyramid without its base: four triangles around an apex, and a hole of four edges
/// (which the check names in its last warning).
vtkSmartPointer<vtkPolyData> Pyramid(std::vector<vtkIdType> extra = {})
{
  std::vector<vtkIdType> triangles{ 4, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0 };
  triangles.insert(triangles.end(), extra.begin(), extra.end());
  return lumen::test::MakePolyData(
    { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1, 2, 2, 0, 0.5, 0.5, -1 }, triangles);
}
} // namespace

TEST(MeshCheck, ACleanMeshIsReturnedAsItIs)
{
  vtkSmartPointer<vtkPolyData> mesh = Pyramid();
  MeshCheckReport report;
  EXPECT_EQ(CheckSurfaceMesh(mesh, "p.vtp", &report).Get(), mesh.Get());
  EXPECT_EQ(report.DuplicateTriangles + report.DegenerateTriangles + report.NonManifoldEdges, 0);
  EXPECT_EQ(
    report.Warnings, std::vector<std::string>{ "p.vtp: 1 hole (a boundary loop of 4 edges)" });
}

TEST(MeshCheck, NaNAndInfinitePointsAreAnErrorWithTheirCount)
{
  vtkSmartPointer<vtkPolyData> mesh = Pyramid();
  mesh->GetPoints()->SetPoint(1, std::numeric_limits<double>::quiet_NaN(), 0, 0);
  mesh->GetPoints()->SetPoint(2, 0, std::numeric_limits<double>::quiet_NaN(), 0);
  try
  {
    CheckSurfaceMesh(mesh, "p.vtp");
    FAIL() << "no error";
  }
  catch (const lumen::Error& e)
  {
    EXPECT_EQ(std::string(e.what()).rfind("p.vtp: 2 points are NaN (of 7)", 0), 0u) << e.what();
  }
  mesh->GetPoints()->SetPoint(2, 0, 0, std::numeric_limits<double>::infinity());
  try
  {
    CheckSurfaceMesh(mesh, "p.vtp");
    FAIL() << "no error";
  }
  catch (const lumen::Error& e)
  {
    EXPECT_EQ(std::string(e.what()).rfind("p.vtp: 1 point is NaN and 1 point is infinite", 0), 0u)
      << e.what();
  }
}

TEST(MeshCheck, DuplicateAndZeroAreaTrianglesAreRemovedWithTheirCellData)
{
  // Two duplicates (the first reversed), a repeated point, and three collinear points (0, 2 and
  // 5 lie on the base's diagonal).
  vtkSmartPointer<vtkPolyData> mesh = Pyramid({ 0, 4, 1, 4, 1, 2, 3, 3, 4, 0, 2, 5 });
  vtkNew<vtkIntArray> ids;
  ids->SetName("Original");
  for (int c = 0; c < 8; ++c)
  {
    ids->InsertNextValue(c);
  }
  mesh->GetCellData()->AddArray(ids);
  MeshCheckReport report;
  vtkSmartPointer<vtkPolyData> clean = CheckSurfaceMesh(mesh, "p.vtp", &report);
  EXPECT_EQ(report.DuplicateTriangles, 2);
  EXPECT_EQ(report.DegenerateTriangles, 2);
  EXPECT_EQ(report.NonManifoldEdges, 0);
  ASSERT_EQ(report.Warnings.size(), 3u);
  EXPECT_EQ(report.Warnings[2], "p.vtp: 1 hole (a boundary loop of 4 edges)");
  EXPECT_EQ(report.Warnings[0],
    "p.vtp: removed 2 duplicate triangles (on the same three points "
    "as another)");
  ASSERT_EQ(clean->GetNumberOfPolys(), 4);
  auto* kept = vtkIntArray::SafeDownCast(clean->GetCellData()->GetArray("Original"));
  ASSERT_NE(kept, nullptr);
  ASSERT_EQ(kept->GetNumberOfTuples(), 4);
  for (int c = 0; c < 4; ++c)
  {
    EXPECT_EQ(kept->GetValue(c), c);
  }
  EXPECT_EQ(mesh->GetNumberOfPolys(), 8); // the input is not changed
}

TEST(MeshCheck, NonManifoldEdgesAreCountedAndAllDefectsLeaveNothingAnError)
{
  // Two more triangles on the edge 4-0 (apex to corner): three or more on it.
  MeshCheckReport report;
  CheckSurfaceMesh(Pyramid({ 4, 0, 6, 0, 4, 5 }), "p.vtp", &report);
  EXPECT_EQ(report.NonManifoldEdges, 1);
  ASSERT_EQ(report.Warnings.size(), 2u);
  EXPECT_EQ(
    report.Warnings[0], "p.vtp: 1 edge is non-manifold (three or more triangles on one edge)");
  // The base's four edges and the two fins' outer edges: one loop through the corners 0 and 4.
  EXPECT_EQ(report.Warnings[1], "p.vtp: 1 hole (a boundary loop of 8 edges)");
  EXPECT_NE(lumen::mesh::NonManifoldNote(report).find("1 edge is non-manifold"), std::string::npos);

  auto line = lumen::test::MakePolyData({ 0, 0, 0, 1, 0, 0, 2, 0, 0 }, { 0, 1, 2, 0, 0, 1 });
  EXPECT_THROW(CheckSurfaceMesh(line, "l.vtp"), lumen::Error);
}
