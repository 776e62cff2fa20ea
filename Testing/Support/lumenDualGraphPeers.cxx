#include "lumenDualGraphPeers.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <string>

namespace lumen
{
namespace test
{
namespace
{

using mesh::BoundaryEdge;
using mesh::DualGraph;
using mesh::MaxDualGraphIndex;
using mesh::MeshEdge;
using mesh::NonManifoldEdge;
using mesh::TriangleMesh;
using mesh::ViewTriangles;

bool IsDegenerate(const vtkIdType* c)
{
  return c[0] == c[1] || c[1] == c[2] || c[2] == c[0];
}

void CheckIds(const TriangleMesh& mesh)
{
  const vtkIdType n = 3 * mesh.NumberOfTriangles;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const vtkIdType id = mesh.Connectivity[i];
    if (id < 0 || id >= mesh.NumberOfPoints)
    {
      throw lumen::Error("dual graph: triangle " + std::to_string(i / 3) + " uses vertex id " +
        std::to_string(id) + ", outside [0, " + std::to_string(mesh.NumberOfPoints) + ")");
    }
  }
}

void CheckSize(const TriangleMesh& mesh)
{
  if (3 * mesh.NumberOfTriangles > MaxDualGraphIndex || mesh.NumberOfPoints > MaxDualGraphIndex)
  {
    throw lumen::Error("dual graph: " + std::to_string(mesh.NumberOfTriangles) + " triangles and " +
      std::to_string(mesh.NumberOfPoints) + " points are too many");
  }
}

} // namespace

DualGraphEdgeList BuildDualGraphFaithful(const TriangleMesh& mesh)
{
  CheckIds(mesh);
  const vtkIdType nt = mesh.NumberOfTriangles;
  DualGraphEdgeList graph;
  graph.NumberOfTriangles = nt;
  // 1: a triplet <u, v, t> for each edge (u, v) of each triangle t (u < v, so both sides of an
  // edge give the same pair).
  std::vector<std::array<vtkIdType, 3>> triplets;
  triplets.reserve(3 * nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const vtkIdType* c = mesh.Connectivity + 3 * t;
    if (IsDegenerate(c))
    {
      graph.DegenerateTriangles.push_back(t);
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = c[k];
      const vtkIdType b = c[(k + 1) % 3];
      triplets.push_back({ std::min(a, b), std::max(a, b), t });
    }
  }
  // 2: sort in increasing order of u, v and t.
  std::sort(triplets.begin(), triplets.end());
  // 3-4: link every pair of triplets with equal (u, v).
  for (size_t i = 0; i < triplets.size();)
  {
    size_t j = i + 1;
    while (
      j < triplets.size() && triplets[j][0] == triplets[i][0] && triplets[j][1] == triplets[i][1])
    {
      ++j;
    }
    const vtkIdType count = static_cast<vtkIdType>(j - i);
    if (count == 1)
    {
      graph.BoundaryEdges.push_back({ triplets[i][0], triplets[i][1], 1 });
    }
    else if (count >= 3)
    {
      graph.NonManifoldEdges.push_back({ triplets[i][0], triplets[i][1], count });
    }
    for (size_t a = i; a < j; ++a)
    {
      for (size_t b = a + 1; b < j; ++b)
      {
        graph.Edges.push_back({ triplets[a][2], triplets[b][2] });
      }
    }
    i = j;
  }
  return graph;
}

DualGraph BuildDualGraphVtk(vtkPolyData* triangles)
{
  std::vector<vtkIdType> storage;
  const TriangleMesh mesh = ViewTriangles(triangles, storage);
  CheckIds(mesh);
  CheckSize(mesh);
  const vtkIdType nt = mesh.NumberOfTriangles;
  DualGraph graph;
  graph.EdgeNeighbor.assign(3 * nt, BoundaryEdge);
  // Degenerate triangles are left out of the graph: a copy without them keeps VTK's links from
  // reporting them as neighbours.
  vtkNew<vtkPolyData> work;
  work->SetPoints(triangles->GetPoints());
  vtkNew<vtkCellArray> polys;
  std::vector<vtkIdType> cellToTriangle;
  cellToTriangle.reserve(nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const vtkIdType* c = mesh.Connectivity + 3 * t;
    if (IsDegenerate(c))
    {
      graph.DegenerateTriangles.push_back(t);
      continue;
    }
    polys->InsertNextCell(3, c);
    cellToTriangle.push_back(t);
  }
  work->SetPolys(polys);
  work->BuildLinks();
  vtkNew<vtkIdList> neighbors;
  const vtkIdType nc = static_cast<vtkIdType>(cellToTriangle.size());
  for (vtkIdType cell = 0; cell < nc; ++cell)
  {
    const vtkIdType t = cellToTriangle[cell];
    const vtkIdType* c = mesh.Connectivity + 3 * t;
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = c[k];
      const vtkIdType b = c[(k + 1) % 3];
      work->GetCellEdgeNeighbors(cell, a, b, neighbors);
      const vtkIdType n = neighbors->GetNumberOfIds();
      if (n == 0)
      {
        graph.BoundaryEdges.push_back({ std::min(a, b), std::max(a, b), 1 });
      }
      else if (n == 1)
      {
        graph.EdgeNeighbor[3 * t + k] =
          static_cast<std::int32_t>(cellToTriangle[neighbors->GetId(0)]);
      }
      else
      {
        graph.EdgeNeighbor[3 * t + k] = NonManifoldEdge;
        // Every triangle around the edge sees it: the smallest one reports it.
        std::vector<vtkIdType> around{ t };
        for (vtkIdType i = 0; i < n; ++i)
        {
          around.push_back(cellToTriangle[neighbors->GetId(i)]);
        }
        std::sort(around.begin(), around.end());
        if (around.front() == t)
        {
          graph.NonManifoldEdges.push_back({ std::min(a, b), std::max(a, b), n + 1 });
          graph.NonManifoldTriangles.push_back(std::move(around));
        }
      }
    }
  }
  // Report each edge once, sorted like the others.
  std::sort(graph.BoundaryEdges.begin(), graph.BoundaryEdges.end());
  std::vector<size_t> order(graph.NonManifoldEdges.size());
  for (size_t i = 0; i < order.size(); ++i)
  {
    order[i] = i;
  }
  std::sort(order.begin(), order.end(),
    [&](size_t x, size_t y) { return graph.NonManifoldEdges[x] < graph.NonManifoldEdges[y]; });
  std::vector<MeshEdge> edges;
  std::vector<std::vector<vtkIdType>> around;
  for (size_t i : order)
  {
    edges.push_back(graph.NonManifoldEdges[i]);
    around.push_back(std::move(graph.NonManifoldTriangles[i]));
  }
  graph.NonManifoldEdges = std::move(edges);
  graph.NonManifoldTriangles = std::move(around);
  return graph;
}

NeighborSets ToNeighborSets(const DualGraph& graph)
{
  const vtkIdType nt = static_cast<vtkIdType>(graph.EdgeNeighbor.size() / 3);
  std::vector<std::vector<vtkIdType>> sets(nt);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType n = graph.EdgeNeighbor[3 * t + k];
      if (n >= 0)
      {
        sets[t].push_back(n);
      }
    }
  }
  for (const auto& around : graph.NonManifoldTriangles)
  {
    for (size_t a = 0; a < around.size(); ++a)
    {
      for (size_t b = a + 1; b < around.size(); ++b)
      {
        sets[around[a]].push_back(around[b]);
        sets[around[b]].push_back(around[a]);
      }
    }
  }
  NeighborSets result;
  result.Offsets.push_back(0);
  for (auto& s : sets)
  {
    std::sort(s.begin(), s.end());
    result.Ids.insert(result.Ids.end(), s.begin(), s.end());
    result.Offsets.push_back(static_cast<vtkIdType>(result.Ids.size()));
  }
  return result;
}

NeighborSets ToNeighborSets(const DualGraphEdgeList& graph)
{
  std::vector<std::vector<vtkIdType>> sets(graph.NumberOfTriangles);
  for (const auto& e : graph.Edges)
  {
    sets[e[0]].push_back(e[1]);
    sets[e[1]].push_back(e[0]);
  }
  NeighborSets result;
  result.Offsets.push_back(0);
  for (auto& s : sets)
  {
    std::sort(s.begin(), s.end());
    result.Ids.insert(result.Ids.end(), s.begin(), s.end());
    result.Offsets.push_back(static_cast<vtkIdType>(result.Ids.size()));
  }
  return result;
}

} // namespace test
} // namespace lumen
