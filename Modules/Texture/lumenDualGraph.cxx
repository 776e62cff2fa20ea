#include "lumenDualGraph.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>

#include <algorithm>
#include <string>
#include <thread>

namespace lumen
{
namespace texture
{
namespace
{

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

// A bucket entry: the half-edge's larger vertex and the half-edge (3 t + k), ordered by both.
inline std::uint64_t MakeEntry(std::uint64_t other, std::uint64_t he, std::uint64_t*)
{
  return (other << 32) | he;
}
inline std::array<std::uint64_t, 2> MakeEntry(
  std::uint64_t other, std::uint64_t he, std::array<std::uint64_t, 2>*)
{
  return { other, he };
}
inline vtkIdType Other(std::uint64_t e)
{
  return static_cast<vtkIdType>(e >> 32);
}
inline vtkIdType HalfEdge(std::uint64_t e)
{
  return static_cast<vtkIdType>(e & 0xffffffffu);
}
inline vtkIdType Other(const std::array<std::uint64_t, 2>& e)
{
  return static_cast<vtkIdType>(e[0]);
}
inline vtkIdType HalfEdge(const std::array<std::uint64_t, 2>& e)
{
  return static_cast<vtkIdType>(e[1]);
}

} // namespace

DualGraph BuildDualGraph(const TriangleMesh& mesh)
{
  DualGraphBuilder builder;
  builder.Build(mesh);
  return builder.TakeGraph();
}

const DualGraph& DualGraphBuilder::Build(const TriangleMesh& mesh)
{
  CheckIds(mesh);
  // 32-bit ids when they fit: half the memory traffic.
  if (3 * mesh.NumberOfTriangles < (vtkIdType(1) << 31) &&
    mesh.NumberOfPoints < (vtkIdType(1) << 31))
  {
    this->BuildWith(mesh, this->Start32, this->Bucket32);
  }
  else
  {
    this->BuildWith(mesh, this->Start64, this->Bucket64);
  }
  return this->Graph;
}

namespace
{
template <class T>
size_t Bytes(const std::vector<T>& v)
{
  return v.capacity() * sizeof(T);
}
} // namespace

size_t DualGraphBuilder::GetMemorySize() const
{
  size_t n = Bytes(this->Graph.EdgeNeighbor) + Bytes(this->Graph.BoundaryEdges) +
    Bytes(this->Graph.NonManifoldEdges) + Bytes(this->Graph.DegenerateTriangles) +
    Bytes(this->Start32) + Bytes(this->Bucket32) + Bytes(this->Start64) + Bytes(this->Bucket64);
  for (const auto& t : this->Graph.NonManifoldTriangles)
  {
    n += Bytes(t);
  }
  for (int half = 0; half < 2; ++half)
  {
    n += Bytes(this->Boundary[half]) + Bytes(this->NonManifold[half]);
  }
  return n;
}

template <class Index, class Entry>
void DualGraphBuilder::BuildWith(
  const TriangleMesh& mesh, std::vector<Index>& start, std::vector<Entry>& bucket)
{
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType np = mesh.NumberOfPoints;
  const vtkIdType* conn = mesh.Connectivity;
  DualGraph& graph = this->Graph;
  // Every half-edge of a non-degenerate triangle is written once below; no fill needed.
  graph.EdgeNeighbor.resize(3 * nt);
  graph.BoundaryEdges.clear();
  graph.NonManifoldEdges.clear();
  graph.NonManifoldTriangles.clear();
  graph.DegenerateTriangles.clear();

  // Counting sort of the half-edges (3 t + k) by their smaller vertex: count, prefix sum,
  // scatter (with the larger vertex, so the pass below reads the buckets only).
  start.assign(np + 1, 0);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const vtkIdType* c = conn + 3 * t;
    if (IsDegenerate(c))
    {
      graph.DegenerateTriangles.push_back(t);
      graph.EdgeNeighbor[3 * t] = graph.EdgeNeighbor[3 * t + 1] = graph.EdgeNeighbor[3 * t + 2] =
        BoundaryEdge;
      continue;
    }
    ++start[(c[0] < c[1] ? c[0] : c[1]) + 1];
    ++start[(c[1] < c[2] ? c[1] : c[2]) + 1];
    ++start[(c[2] < c[0] ? c[2] : c[0]) + 1];
  }
  for (vtkIdType v = 0; v < np; ++v)
  {
    start[v + 1] += start[v];
  }
  bucket.resize(start[np]);
  Entry* const entries = bucket.data();
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const vtkIdType* c = conn + 3 * t;
    if (IsDegenerate(c))
    {
      continue;
    }
    const std::uint64_t he = static_cast<std::uint64_t>(3 * t);
    // start[lo] is advanced while filling, then restored below by the shift.
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = c[k], b = c[k == 2 ? 0 : k + 1];
      const vtkIdType lo = a < b ? a : b, hi = a < b ? b : a;
      entries[start[lo]++] =
        MakeEntry(static_cast<std::uint64_t>(hi), he + k, static_cast<Entry*>(nullptr));
    }
  }
  // start[v] now holds the end of bucket v, that is the start of bucket v + 1.
  for (vtkIdType v = np; v > 0; --v)
  {
    start[v] = start[v - 1];
  }
  start[0] = 0;

  // One pass over each bucket (a vertex's edges to larger vertices, a handful): sort by the
  // larger vertex, then runs of equal keys are the triangles on one edge. The vertex range is
  // split in two halves at a fixed place, the second on another thread when there are two
  // cores; each half writes its own half-edges and its own reports, joined in vertex order.
  auto pass = [&, entries](vtkIdType vBegin, vtkIdType vEnd, int half)
  {
    std::vector<MeshEdge>& boundary = this->Boundary[half];
    std::vector<MeshEdge>& nonManifold = this->NonManifold[half];
    std::vector<std::vector<vtkIdType>>& around = this->Around[half];
    boundary.clear();
    nonManifold.clear();
    around.clear();
    vtkIdType* const neighbor = graph.EdgeNeighbor.data();
    for (vtkIdType v = vBegin; v < vEnd; ++v)
    {
      Entry* const first = entries + start[v];
      Entry* const last = entries + start[v + 1];
      if (last - first == 2)
      {
        if (first[1] < first[0])
        {
          std::swap(first[0], first[1]);
        }
      }
      else if (last - first > 2)
      {
        for (Entry* i = first + 1; i < last; ++i)
        {
          const Entry key = *i;
          Entry* j = i;
          while (j > first && key < *(j - 1))
          {
            *j = *(j - 1);
            --j;
          }
          *j = key;
        }
      }
      for (Entry* run = first; run < last;)
      {
        const vtkIdType other = Other(*run);
        Entry* end = run + 1;
        while (end < last && Other(*end) == other)
        {
          ++end;
        }
        const vtkIdType count = end - run;
        if (count == 2)
        {
          const vtkIdType h0 = HalfEdge(run[0]), h1 = HalfEdge(run[1]);
          neighbor[h0] = h1 / 3;
          neighbor[h1] = h0 / 3;
        }
        else if (count == 1)
        {
          neighbor[HalfEdge(run[0])] = BoundaryEdge;
          boundary.push_back({ v, other, 1 });
        }
        else
        {
          nonManifold.push_back({ v, other, count });
          std::vector<vtkIdType> triangles;
          triangles.reserve(count);
          for (Entry* i = run; i < end; ++i)
          {
            neighbor[HalfEdge(*i)] = NonManifoldEdge;
            triangles.push_back(HalfEdge(*i) / 3);
          }
          around.push_back(std::move(triangles));
        }
        run = end;
      }
    }
  };
  const vtkIdType middle = np / 2;
  if (nt < 16384 || std::thread::hardware_concurrency() < 2)
  {
    pass(0, middle, 0);
    pass(middle, np, 1);
  }
  else
  {
    std::thread other([&pass, middle, np] { pass(middle, np, 1); });
    pass(0, middle, 0);
    other.join();
  }
  for (int half = 0; half < 2; ++half)
  {
    graph.BoundaryEdges.insert(
      graph.BoundaryEdges.end(), this->Boundary[half].begin(), this->Boundary[half].end());
    graph.NonManifoldEdges.insert(
      graph.NonManifoldEdges.end(), this->NonManifold[half].begin(), this->NonManifold[half].end());
    for (auto& triangles : this->Around[half])
    {
      graph.NonManifoldTriangles.push_back(std::move(triangles));
    }
  }
}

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
        graph.EdgeNeighbor[3 * t + k] = cellToTriangle[neighbors->GetId(0)];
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

TriangleMesh ViewTriangles(vtkPolyData* mesh, std::vector<vtkIdType>& storage)
{
  TriangleMesh view;
  if (!mesh)
  {
    return view;
  }
  view.NumberOfPoints = mesh->GetNumberOfPoints();
  vtkCellArray* polys = mesh->GetPolys();
  if (!polys || polys->GetNumberOfCells() == 0)
  {
    return view;
  }
  const vtkIdType nc = polys->GetNumberOfCells();
  if (polys->GetNumberOfConnectivityIds() != 3 * nc)
  {
    throw lumen::Error("mesh has polygons that are not triangles (triangulate it first)");
  }
  for (vtkIdType c = 0; c < nc; ++c)
  {
    if (polys->GetCellSize(c) != 3)
    {
      throw lumen::Error(
        "mesh polygon " + std::to_string(c) + " is not a triangle (triangulate it first)");
    }
  }
  view.NumberOfTriangles = nc;
  if (polys->IsStorage64Bit() && sizeof(vtkIdType) == 8)
  {
    view.Connectivity =
      reinterpret_cast<const vtkIdType*>(polys->GetConnectivityArray64()->GetPointer(0));
  }
  else
  {
    storage.resize(3 * nc);
    for (vtkIdType i = 0; i < 3 * nc; ++i)
    {
      storage[i] = polys->GetConnectivityArray()->GetComponent(i, 0);
    }
    view.Connectivity = storage.data();
  }
  return view;
}

} // namespace texture
} // namespace lumen
