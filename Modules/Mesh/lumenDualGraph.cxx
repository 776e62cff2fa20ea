#include "lumenDualGraph.h"

#include "lumenError.h"
#include "lumenTwoHalves.h"

#include <algorithm>
#include <string>

namespace lumen
{
namespace mesh
{
namespace
{

bool IsDegenerate(const vtkIdType* c)
{
  return c[0] == c[1] || c[1] == c[2] || c[2] == c[0];
}

// Loops shorter than this run both halves on the calling thread.
constexpr vtkIdType TwoHalvesMinimum = 16384;

// 32-bit ids (half the memory traffic of 64-bit ones): every half-edge and vertex id must fit.
void CheckSize(const TriangleMesh& mesh)
{
  if (3 * mesh.NumberOfTriangles > MaxDualGraphIndex || mesh.NumberOfPoints > MaxDualGraphIndex)
  {
    throw lumen::Error("dual graph: " + std::to_string(mesh.NumberOfTriangles) + " triangles and " +
      std::to_string(mesh.NumberOfPoints) + " points; at most " +
      std::to_string(MaxDualGraphIndex / 3) + " triangles and " +
      std::to_string(MaxDualGraphIndex) + " points are supported");
  }
}

} // namespace

DualGraph BuildDualGraph(const TriangleMesh& mesh, const Progress& progress)
{
  DualGraphBuilder builder;
  builder.Build(mesh, progress);
  return builder.TakeGraph();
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
    Bytes(this->Next[0]) + Bytes(this->Next[1]) + Bytes(this->Bucket);
  for (const auto& t : this->Graph.NonManifoldTriangles)
  {
    n += Bytes(t);
  }
  for (int half = 0; half < 2; ++half)
  {
    n +=
      Bytes(this->Boundary[half]) + Bytes(this->NonManifold[half]) + Bytes(this->Degenerate[half]);
  }
  return n;
}

const DualGraph& DualGraphBuilder::Build(const TriangleMesh& mesh, const Progress& progress)
{
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType np = mesh.NumberOfPoints;
  if (nt < 0 || np < 0)
  {
    throw lumen::Error("dual graph: negative number of triangles or points");
  }
  CheckSize(mesh);
  progress.Report(0.0);
  DualGraph& graph = this->Graph;
  // Every half-edge is written once below; no fill needed.
  detail::ResizeInSteps(graph.EdgeNeighbor, 3 * nt, progress, 0.0);
  graph.BoundaryEdges.clear();
  graph.NonManifoldEdges.clear();
  graph.NonManifoldTriangles.clear();
  graph.DegenerateTriangles.clear();
  this->CountHalfEdges(mesh, progress);
  progress.Report(0.3);
  this->ScatterHalfEdges(mesh, progress);
  progress.Report(0.6);
  this->LinkBuckets(np, progress);
  progress.CheckCancelled();
  this->JoinReports();
  progress.Report(1.0);
  return graph;
}

void DualGraphBuilder::CountHalfEdges(const TriangleMesh& mesh, const Progress& progress)
{
  detail::HalvesProgress steps(progress, mesh.NumberOfTriangles, 0.0, 0.3);
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType np = mesh.NumberOfPoints;
  const vtkIdType* conn = mesh.Connectivity;
  std::int32_t* const neighbor = this->Graph.EdgeNeighbor.data();
  // Counting sort of the half-edges (3 t + k) by their smaller vertex, the triangles in two
  // halves (one per core): each half counts its own half-edges per vertex, so that bucket v
  // holds half 0's entries of v, then half 1's. The ids are checked on the way.
  this->Next[0].assign(np, 0);
  this->Next[1].assign(np, 0);
  vtkIdType bad[2] = { -1, -1 };
  detail::TwoHalves(nt, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      std::uint32_t* const count = this->Next[half].data();
      std::vector<vtkIdType>& degenerate = this->Degenerate[half];
      degenerate.clear();
      const auto n = static_cast<std::uint64_t>(np);
      for (vtkIdType t = begin; t < end; ++t)
      {
        if (!steps.Step(t))
        {
          return;
        }
        const vtkIdType* c = conn + 3 * t;
        if (static_cast<std::uint64_t>(c[0]) >= n || static_cast<std::uint64_t>(c[1]) >= n ||
          static_cast<std::uint64_t>(c[2]) >= n)
        {
          bad[half] = t;
          return;
        }
        if (IsDegenerate(c))
        {
          degenerate.push_back(t);
          neighbor[3 * t] = neighbor[3 * t + 1] = neighbor[3 * t + 2] = BoundaryEdge;
          continue;
        }
        ++count[c[0] < c[1] ? c[0] : c[1]];
        ++count[c[1] < c[2] ? c[1] : c[2]];
        ++count[c[2] < c[0] ? c[2] : c[0]];
      }
    });
  for (int half = 0; half < 2; ++half)
  {
    if (bad[half] >= 0)
    {
      const vtkIdType* c = conn + 3 * bad[half];
      const vtkIdType id = static_cast<std::uint64_t>(c[0]) >= static_cast<std::uint64_t>(np) ? c[0]
        : static_cast<std::uint64_t>(c[1]) >= static_cast<std::uint64_t>(np)                  ? c[1]
                                                                             : c[2];
      throw lumen::Error("dual graph: triangle " + std::to_string(bad[half]) + " uses vertex id " +
        std::to_string(id) + ", outside [0, " + std::to_string(np) + ")");
    }
  }
  progress.CheckCancelled();
  // Prefix sum: Next[0][v] becomes where half 0 writes v's entries, Next[1][v] where half 1
  // does. After the scatter Next[1][v] is the end of bucket v (the start of bucket v + 1).
  std::uint32_t* const next0 = this->Next[0].data();
  std::uint32_t* const next1 = this->Next[1].data();
  std::uint32_t running = 0;
  for (vtkIdType v = 0; v < np; ++v)
  {
    const std::uint32_t c0 = next0[v], c1 = next1[v];
    next0[v] = running;
    next1[v] = running + c0;
    running += c0 + c1;
  }
  detail::ResizeInSteps(this->Bucket, running, progress, 0.3);
}

void DualGraphBuilder::ScatterHalfEdges(const TriangleMesh& mesh, const Progress& progress)
{
  detail::HalvesProgress steps(progress, mesh.NumberOfTriangles, 0.3, 0.6);
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType* conn = mesh.Connectivity;
  std::uint32_t* const next0 = this->Next[0].data();
  std::uint32_t* const next1 = this->Next[1].data();
  std::uint64_t* const entries = this->Bucket.data();
  // Each entry keeps the larger vertex with the half-edge, so the pass below reads the buckets
  // only.
  detail::TwoHalves(nt, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      std::uint32_t* const next = half == 0 ? next0 : next1;
      for (vtkIdType t = begin; t < end; ++t)
      {
        if (!steps.Step(t))
        {
          return;
        }
        const vtkIdType* c = conn + 3 * t;
        if (IsDegenerate(c))
        {
          continue;
        }
        const auto he = static_cast<std::uint64_t>(3 * t);
        for (int k = 0; k < 3; ++k)
        {
          const vtkIdType a = c[k], b = c[k == 2 ? 0 : k + 1];
          const vtkIdType lo = a < b ? a : b, hi = a < b ? b : a;
          entries[next[lo]++] = (static_cast<std::uint64_t>(hi) << 32) | (he + k);
        }
      }
    });
  progress.CheckCancelled();
}

void DualGraphBuilder::LinkBuckets(vtkIdType np, const Progress& progress)
{
  detail::HalvesProgress steps(progress, np, 0.6, 1.0);
  std::int32_t* const neighbor = this->Graph.EdgeNeighbor.data();
  const std::uint32_t* const next1 = this->Next[1].data();
  std::uint64_t* const entries = this->Bucket.data();
  // One pass over each bucket (a vertex's edges to larger vertices, a handful): sort by the
  // larger vertex, then runs of equal keys are the triangles on one edge. The vertex range is
  // split in two halves; each half writes its own half-edges and its own reports, joined in
  // vertex order.
  detail::TwoHalves(np, TwoHalvesMinimum,
    [&, entries](vtkIdType vBegin, vtkIdType vEnd, int half)
    {
      std::vector<MeshEdge>& boundary = this->Boundary[half];
      std::vector<MeshEdge>& nonManifold = this->NonManifold[half];
      std::vector<std::vector<vtkIdType>>& around = this->Around[half];
      boundary.clear();
      nonManifold.clear();
      around.clear();
      for (vtkIdType v = vBegin; v < vEnd; ++v)
      {
        if (!steps.Step(v))
        {
          return;
        }
        std::uint64_t* const first = entries + (v == 0 ? 0 : next1[v - 1]);
        std::uint64_t* const last = entries + next1[v];
        if (last - first == 2)
        {
          if (first[1] < first[0])
          {
            std::swap(first[0], first[1]);
          }
        }
        else if (last - first > 2)
        {
          for (std::uint64_t* i = first + 1; i < last; ++i)
          {
            const std::uint64_t key = *i;
            std::uint64_t* j = i;
            while (j > first && key < *(j - 1))
            {
              *j = *(j - 1);
              --j;
            }
            *j = key;
          }
        }
        for (std::uint64_t* run = first; run < last;)
        {
          const std::uint64_t other = *run >> 32;
          std::uint64_t* end = run + 1;
          while (end < last && (*end >> 32) == other)
          {
            ++end;
          }
          const vtkIdType count = end - run;
          const auto h0 = static_cast<std::uint32_t>(run[0]);
          if (count == 2)
          {
            const auto h1 = static_cast<std::uint32_t>(run[1]);
            neighbor[h0] = static_cast<std::int32_t>(h1 / 3);
            neighbor[h1] = static_cast<std::int32_t>(h0 / 3);
          }
          else if (count == 1)
          {
            neighbor[h0] = BoundaryEdge;
            boundary.push_back({ v, static_cast<vtkIdType>(other), 1 });
          }
          else
          {
            nonManifold.push_back({ v, static_cast<vtkIdType>(other), count });
            std::vector<vtkIdType> triangles;
            triangles.reserve(count);
            for (std::uint64_t* i = run; i < end; ++i)
            {
              const auto h = static_cast<std::uint32_t>(*i);
              neighbor[h] = NonManifoldEdge;
              triangles.push_back(h / 3);
            }
            around.push_back(std::move(triangles));
          }
          run = end;
        }
      }
    });
}

void DualGraphBuilder::JoinReports()
{
  DualGraph& graph = this->Graph;
  for (int half = 0; half < 2; ++half)
  {
    graph.DegenerateTriangles.insert(graph.DegenerateTriangles.end(),
      this->Degenerate[half].begin(), this->Degenerate[half].end());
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

} // namespace mesh
} // namespace lumen
