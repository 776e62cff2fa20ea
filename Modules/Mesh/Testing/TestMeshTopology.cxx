// DescribeTopology and its warning: components (point-connected, as
// vtkPolyDataConnectivityFilter's regions) counted largest first with their triangles and bounds,
// boundary loops with their edge counts, edges whose two triangles are wound the same way, and
// nothing to say about a closed, consistently wound sphere.
#include "lumenMeshCheck.h"
#include "lumenMeshTopology.h"
#include "lumenTestMeshes.h"

#include <vtkAppendPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <gtest/gtest.h>

using lumen::mesh::DescribeTopology;
using lumen::mesh::MeshTopology;
using lumen::mesh::TopologyWarning;

namespace
{
vtkSmartPointer<vtkPolyData> Moved(vtkPolyData* mesh, double dx, double scale = 1.0)
{
  vtkNew<vtkTransform> transform;
  transform->Translate(dx, 0, 0);
  transform->Scale(scale, scale, scale);
  vtkNew<vtkTransformPolyDataFilter> filter;
  filter->SetInputData(mesh);
  filter->SetTransform(transform);
  filter->Update();
  return filter->GetOutput();
}

vtkSmartPointer<vtkPolyData> Append(const std::vector<vtkSmartPointer<vtkPolyData>>& meshes)
{
  vtkNew<vtkAppendPolyData> append;
  for (const auto& mesh : meshes)
  {
    append->AddInputData(mesh);
  }
  append->Update();
  return append->GetOutput();
}

vtkIdType VtkRegions(vtkPolyData* mesh)
{
  vtkNew<vtkPolyDataConnectivityFilter> peer;
  peer->SetInputData(mesh);
  peer->SetExtractionModeToAllRegions();
  peer->Update();
  return peer->GetNumberOfExtractedRegions();
}
} // namespace

TEST(MeshTopology, AClosedSphereIsOneComponentWithNothingToSay)
{
  vtkSmartPointer<vtkPolyData> sphere = lumen::test::MakeSphere(24);
  const MeshTopology t = DescribeTopology(sphere);
  ASSERT_EQ(t.Components.size(), 1u);
  EXPECT_EQ(t.Components[0].Triangles, sphere->GetNumberOfPolys());
  double bounds[6];
  sphere->GetBounds(bounds);
  for (int i = 0; i < 6; ++i)
  {
    EXPECT_DOUBLE_EQ(t.Components[0].Bounds[i], bounds[i]);
  }
  EXPECT_TRUE(t.BoundaryLoops.empty());
  EXPECT_EQ(t.InconsistentEdges, 0);
  EXPECT_EQ(TopologyWarning(t, "s.vtp"), "");
}

TEST(MeshTopology, AnOpenTubeHasTwoLoopsOfItsRingsEdges)
{
  const MeshTopology t = DescribeTopology(lumen::test::MakeTube(16, 10));
  ASSERT_EQ(t.BoundaryLoops.size(), 2u);
  EXPECT_EQ(t.BoundaryLoops[0], 16);
  EXPECT_EQ(t.BoundaryLoops[1], 16);
  EXPECT_EQ(t.BoundaryEdges, 32);
  EXPECT_EQ(t.InconsistentEdges, 0);
  EXPECT_EQ(TopologyWarning(t, "t.vtp"), "t.vtp: 2 holes (boundary loops of 16, 16 edges)");
}

TEST(MeshTopology, ComponentsAreCountedLargestFirstWithTheirBounds)
{
  vtkSmartPointer<vtkPolyData> small = Moved(lumen::test::MakeSphere(8), 50.0, 0.5);
  vtkSmartPointer<vtkPolyData> large = lumen::test::MakeSphere(24);
  // The smaller one first in the file: the order must come from the sizes.
  vtkSmartPointer<vtkPolyData> both = Append({ small, large });
  const MeshTopology t = DescribeTopology(both);
  ASSERT_EQ(t.Components.size(), 2u);
  EXPECT_EQ(static_cast<vtkIdType>(t.Components.size()), VtkRegions(both));
  EXPECT_EQ(t.Components[0].Triangles, large->GetNumberOfPolys());
  EXPECT_EQ(t.Components[1].Triangles, small->GetNumberOfPolys());
  double bounds[6];
  small->GetBounds(bounds);
  for (int i = 0; i < 6; ++i)
  {
    EXPECT_DOUBLE_EQ(t.Components[1].Bounds[i], bounds[i]);
  }
  // Every point of the small sphere (the first in the file) is labelled 1, of the large one 0.
  ASSERT_EQ(t.PointComponent.size(), static_cast<size_t>(both->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < both->GetNumberOfPoints(); ++i)
  {
    ASSERT_EQ(t.PointComponent[i], i < small->GetNumberOfPoints() ? 1 : 0) << i;
  }
  EXPECT_EQ(t.Components[1].FirstPoint, 0);
  const std::string warning = TopologyWarning(t, "b.vtp");
  EXPECT_EQ(warning.rfind(
              "b.vtp: 2 components (largest first: " + std::to_string(large->GetNumberOfPolys()) +
                " triangles in [-10.0, 10.0] x [-10.0, 10.0] x [-10.0, 10.0] mm; " +
                std::to_string(small->GetNumberOfPolys()) + " triangles in [45.1, 54.9] x",
              0),
    0u)
    << warning;
  EXPECT_EQ(warning.find("hole"), std::string::npos) << warning;
}

TEST(MeshTopology, ManyComponentsAreListedFiveThenSummed)
{
  std::vector<vtkSmartPointer<vtkPolyData>> spheres;
  vtkIdType rest = 0;
  for (int i = 0; i < 7; ++i)
  {
    spheres.push_back(Moved(lumen::test::MakeSphere(20 - 2 * i), 30.0 * i));
    rest += i >= 5 ? spheres.back()->GetNumberOfPolys() : 0;
  }
  const MeshTopology t = DescribeTopology(Append(spheres));
  ASSERT_EQ(t.Components.size(), 7u);
  for (size_t i = 1; i < t.Components.size(); ++i)
  {
    EXPECT_GT(t.Components[i - 1].Triangles, t.Components[i].Triangles);
  }
  const std::string warning = TopologyWarning(t, "m.vtp");
  EXPECT_NE(warning.find("; and 2 more of " + std::to_string(rest) + " triangles in all)"),
    std::string::npos)
    << warning;
}

TEST(MeshTopology, AFlippedTriangleGivesItsThreeEdges)
{
  vtkSmartPointer<vtkPolyData> sphere = lumen::test::MakeSphere(16);
  vtkNew<vtkIdList> ids;
  sphere->GetPolys()->GetCellAtId(40, ids);
  sphere->GetPolys()->ReplaceCellAtId(40, { ids->GetId(0), ids->GetId(2), ids->GetId(1) });
  const MeshTopology t = DescribeTopology(sphere);
  EXPECT_EQ(t.InconsistentEdges, 3);
  EXPECT_TRUE(t.BoundaryLoops.empty());
  EXPECT_EQ(TopologyWarning(t, "f.vtp"),
    "f.vtp: 3 edges where neighbouring triangles are wound inconsistently (both traverse the "
    "edge in the same direction)");
  // A Moebius strip cannot be wound consistently: at least one edge is, whatever the winding.
  EXPECT_GT(DescribeTopology(lumen::test::MakeMoebiusStrip(40, 2)).InconsistentEdges, 0);
}

TEST(MeshTopology, QuadsAreSplitAndAHoleIsNamedWithEverythingElse)
{
  // A cube of six quads, one of them missing, and a separate triangle far away.
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 8; ++i)
  {
    points->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  }
  points->InsertNextPoint(10, 0, 0);
  points->InsertNextPoint(11, 0, 0);
  points->InsertNextPoint(10, 1, 0);
  vtkNew<vtkCellArray> polys;
  polys->InsertNextCell({ 0, 2, 3, 1 });
  polys->InsertNextCell({ 0, 1, 5, 4 });
  polys->InsertNextCell({ 0, 4, 6, 2 });
  polys->InsertNextCell({ 1, 3, 7, 5 });
  polys->InsertNextCell({ 2, 6, 7, 3 });
  polys->InsertNextCell({ 8, 9, 10 });
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  const MeshTopology t = DescribeTopology(mesh);
  ASSERT_EQ(t.Components.size(), 2u);
  EXPECT_EQ(t.Components[0].Triangles, 10);
  EXPECT_EQ(t.InconsistentEdges, 0);
  ASSERT_EQ(t.BoundaryLoops.size(), 2u);
  EXPECT_EQ(t.BoundaryLoops[0], 4);
  EXPECT_EQ(t.BoundaryLoops[1], 3);
  const std::string warning = TopologyWarning(t, "c.obj");
  EXPECT_NE(
    warning.find("[0.0, 0.0] mm) and 2 holes (boundary loops of 4, 3 edges)"), std::string::npos)
    << warning;
  // After the check's removals, the surface check gives the same line among its warnings.
  lumen::mesh::MeshCheckReport report;
  lumen::mesh::CheckSurfaceMesh(lumen::test::MakeTube(16, 10), "t.vtp", &report);
  ASSERT_EQ(report.Warnings.size(), 1u);
  EXPECT_EQ(report.Warnings[0], "t.vtp: 2 holes (boundary loops of 16, 16 edges)");
}
