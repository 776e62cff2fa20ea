// The dual graph must equal the report's Algorithm 1 (and VTK's edge neighbours) exactly:
// the same neighbour set per triangle and the same boundary, non-manifold and degenerate reports.
#include "lumenDualGraph.h"
#include "lumenDualGraphPeers.h"
#include "lumenError.h"
#include "lumenTestMeshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <string>

using namespace lumen::mesh;
using lumen::test::BuildDualGraphFaithful;
using lumen::test::BuildDualGraphVtk;
using lumen::test::DualGraphEdgeList;
using lumen::test::NeighborSets;
using lumen::test::ToNeighborSets;

namespace
{

void ExpectIdentical(vtkPolyData* mesh, const char* what)
{
  std::vector<vtkIdType> storage;
  const TriangleMesh view = ViewTriangles(mesh, storage);
  const DualGraph fast = BuildDualGraph(view);
  const DualGraphEdgeList faithful = BuildDualGraphFaithful(view);
  const DualGraph vtk = BuildDualGraphVtk(mesh);
  const NeighborSets reference = ToNeighborSets(faithful);
  EXPECT_TRUE(ToNeighborSets(fast) == reference) << what;
  EXPECT_TRUE(ToNeighborSets(vtk) == reference) << what;
  EXPECT_EQ(fast.BoundaryEdges, faithful.BoundaryEdges) << what;
  EXPECT_EQ(vtk.BoundaryEdges, faithful.BoundaryEdges) << what;
  EXPECT_EQ(fast.NonManifoldEdges, faithful.NonManifoldEdges) << what;
  EXPECT_EQ(vtk.NonManifoldEdges, faithful.NonManifoldEdges) << what;
  EXPECT_EQ(fast.NonManifoldTriangles, vtk.NonManifoldTriangles) << what;
  EXPECT_EQ(fast.DegenerateTriangles, faithful.DegenerateTriangles) << what;
  EXPECT_EQ(vtk.DegenerateTriangles, faithful.DegenerateTriangles) << what;
  EXPECT_EQ(fast.EdgeNeighbor, vtk.EdgeNeighbor) << what;
}

} // namespace

TEST(DualGraph, TubeHasThreeNeighboursInsideAndBoundaryAtTheEnds)
{
  const int around = 12, along = 5;
  auto tube = lumen::test::MakeTube(around, along);
  std::vector<vtkIdType> storage;
  const DualGraph graph = BuildDualGraph(ViewTriangles(tube, storage));
  EXPECT_EQ(graph.BoundaryEdges.size(), 2u * around);
  EXPECT_TRUE(graph.NonManifoldEdges.empty());
  EXPECT_TRUE(graph.DegenerateTriangles.empty());
  // Triangle 1 of quad (i, j) is (a, d, c): across a-d lies triangle 0 of the same quad.
  EXPECT_EQ(graph.EdgeNeighbor[3 * 1 + 0], 0);
  EXPECT_EQ(graph.EdgeNeighbor[3 * 0 + 2], 1);
  // Triangle 0 (a, b, d) of the first ring has its a-b edge on the boundary.
  EXPECT_EQ(graph.EdgeNeighbor[3 * 0 + 0], BoundaryEdge);
  const NeighborSets sets = ToNeighborSets(graph);
  int three = 0;
  for (size_t t = 0; t + 1 < sets.Offsets.size(); ++t)
  {
    three += sets.Offsets[t + 1] - sets.Offsets[t] == 3;
  }
  EXPECT_EQ(three, 2 * around * along - 2 * around);
}

TEST(DualGraph, FastEqualsFaithfulOnRandomSoups)
{
  for (unsigned seed = 1; seed <= 20; ++seed)
  {
    auto soup = lumen::test::MakeRandomSoup(30 + seed, 200 + 10 * seed, seed);
    ExpectIdentical(soup, "random soup");
  }
  // The soups do exercise every case.
  auto soup = lumen::test::MakeRandomSoup(30, 400, 7);
  std::vector<vtkIdType> storage;
  const DualGraph graph = BuildDualGraph(ViewTriangles(soup, storage));
  EXPECT_FALSE(graph.NonManifoldEdges.empty());
  EXPECT_FALSE(graph.BoundaryEdges.empty());
  EXPECT_FALSE(graph.DegenerateTriangles.empty());
}

TEST(DualGraph, FastEqualsFaithfulOnMarchingCubesAndShuffledMeshes)
{
  auto mc = lumen::test::MakeMarchingCubes(40);
  ASSERT_GT(mc->GetNumberOfPolys(), 5000);
  ExpectIdentical(mc, "marching cubes");
  ExpectIdentical(lumen::test::Shuffle(mc, 3), "shuffled marching cubes");
  ExpectIdentical(lumen::test::Shuffle(lumen::test::MakeTube(40, 30), 5), "shuffled tube");
  ExpectIdentical(lumen::test::Shuffle(lumen::test::MakeSphere(30), 9), "shuffled sphere");
}

TEST(DualGraph, NonManifoldFinIsReportedWithAllItsTriangles)
{
  // Three triangles on edge (0, 1), plus one more on the boundary.
  auto mesh = lumen::test::MakePolyData({ 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 1, 1, 1 },
    { 0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 2, 5 });
  ExpectIdentical(mesh, "fin");
  std::vector<vtkIdType> storage;
  const DualGraph graph = BuildDualGraph(ViewTriangles(mesh, storage));
  ASSERT_EQ(graph.NonManifoldEdges.size(), 1u);
  EXPECT_EQ(graph.NonManifoldEdges[0], (MeshEdge{ 0, 1, 3 }));
  EXPECT_EQ(graph.NonManifoldTriangles[0], (std::vector<vtkIdType>{ 0, 1, 2 }));
  EXPECT_EQ(graph.EdgeNeighbor[0], NonManifoldEdge);
  EXPECT_EQ(graph.EdgeNeighbor[3 * 0 + 1], 3); // edge (1, 2) is shared with triangle 3
  const NeighborSets sets = ToNeighborSets(graph);
  EXPECT_EQ(
    std::vector<vtkIdType>(sets.Ids.begin() + sets.Offsets[0], sets.Ids.begin() + sets.Offsets[1]),
    (std::vector<vtkIdType>{ 1, 2, 3 }));
}

TEST(DualGraph, BadVertexIdIsAnErrorNamingTheTriangle)
{
  const std::vector<vtkIdType> conn{ 0, 1, 2, 0, 2, 7 };
  TriangleMesh mesh{ conn.data(), 2, 3 };
  try
  {
    BuildDualGraph(mesh);
    FAIL() << "no error";
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("triangle 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BuildDualGraphFaithful(mesh), lumen::Error);
}

TEST(DualGraph, NonTrianglePolygonIsAnError)
{
  auto mesh = lumen::test::MakePolyData({ 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 }, {});
  const vtkIdType quad[4] = { 0, 1, 2, 3 };
  mesh->GetPolys()->InsertNextCell(4, quad);
  std::vector<vtkIdType> storage;
  EXPECT_THROW(ViewTriangles(mesh, storage), lumen::Error);
}

TEST(DualGraph, MeshTooLargeForThirtyTwoBitIdsIsAnError)
{
  // Checked before any triangle is read: the connectivity here is far shorter than claimed.
  const std::vector<vtkIdType> conn{ 0, 1, 2 };
  const TriangleMesh triangles{ conn.data(), MaxDualGraphIndex / 3 + 1, 3 };
  EXPECT_THROW(BuildDualGraph(triangles), lumen::Error);
  const TriangleMesh points{ conn.data(), 1, MaxDualGraphIndex + 1 };
  EXPECT_THROW(BuildDualGraph(points), lumen::Error);
  EXPECT_NO_THROW(BuildDualGraph(TriangleMesh{ conn.data(), 1, 3 }));
}

TEST(DualGraph, ReportsProgressAndStopsWhenCancelled)
{
  auto tube = lumen::test::MakeTube(100, 400);
  std::vector<vtkIdType> storage;
  const TriangleMesh view = ViewTriangles(tube, storage);
  std::vector<double> reported;
  const lumen::Progress progress(
    [&reported](double fraction, const std::string&) { reported.push_back(fraction); });
  const DualGraph graph = BuildDualGraph(view, progress);
  EXPECT_TRUE(graph.EdgeNeighbor == BuildDualGraph(view).EdgeNeighbor);
  ASSERT_GE(reported.size(), 3u);
  EXPECT_TRUE(std::is_sorted(reported.begin(), reported.end()));
  EXPECT_EQ(reported.back(), 1.0);

  // Cancelled from the first report on: no graph.
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  const lumen::Progress cancelling(
    [cancel](double, const std::string&) { cancel->store(true); }, cancel);
  EXPECT_THROW(BuildDualGraph(view, cancelling), lumen::CancelledError);
}
