// The texture stage against its peers, in the same run, on tube meshes of the report's Table 6.1
// sizes (2,560, 667,900 and 4,007,400 triangles):
// - the dual graph: Lumen fresh (BuildDualGraph allocates, as a user's first call does) and
//   reused (DualGraphBuilder keeps its buffers), each on one thread and on all cores (threads:0),
//   vs the report's Algorithm 1 (sorted triplets), VTK's edge neighbours (BuildLinks +
//   GetCellEdgeNeighbors) and meshoptimizer's meshopt_generateAdjacencyIndexBuffer, all three
//   single-threaded as they are written;
// - the lapped texture mapping (Algorithm 2), fresh and reused, on one and two threads, vs the same
//   mapping with the overlap test at every step.
// Every benchmark checks its result against the others' (the same neighbours for every edge, the
// same texture coordinates for every point) and fails loudly if it differs (lumenBenchmarkCheck.h).
// Counters: triangles, coverage, flipped triangles and the working memory over the mesh's own.
#include "lumenBenchmarkCheck.h"
#include "lumenDualGraph.h"
#include "lumenDualGraphPeers.h"
#include "lumenLappedTexture.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>

#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <cmath>
#include <map>
#include <utility>

namespace
{

// A tube of around x along quads (two triangles each), radius 10 mm, 1 mm rings.
struct Tube
{
  vtkSmartPointer<vtkPolyData> Mesh;
  std::vector<vtkIdType> Storage;
  lumen::mesh::TriangleMesh View;
  const double* Points = nullptr;
  // For meshoptimizer: 32-bit indices and float positions (made once, not timed).
  std::vector<unsigned int> Indices;
  std::vector<float> FloatPoints;
};

const Tube& GetTube(int64_t triangles)
{
  static std::map<int64_t, Tube> cache;
  auto found = cache.find(triangles);
  if (found != cache.end())
  {
    return found->second;
  }
  // The report's sizes as 2 x around x along: 2,560 = 2 x 32 x 40, 667,900 = 2 x 50 x 6,679
  // and 4,007,400 = 2 x 50 x 40,074.
  int around = 32;
  if (triangles % (2 * around) != 0)
  {
    around = 50;
  }
  const int64_t along = triangles / (2 * around);
  Tube& tube = cache[triangles];
  tube.Mesh = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(around * (along + 1));
  for (int64_t j = 0; j <= along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double a = 2.0 * M_PI * i / around;
      points->SetPoint(j * around + i, 10.0 * std::cos(a), 10.0 * std::sin(a), 1.0 * j);
    }
  }
  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(2 * around * along, 6 * around * along);
  for (int64_t j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const vtkIdType a = j * around + i, b = j * around + (i + 1) % around;
      const vtkIdType t0[3] = { a, b, b + around };
      const vtkIdType t1[3] = { a, b + around, a + around };
      polys->InsertNextCell(3, t0);
      polys->InsertNextCell(3, t1);
    }
  }
  tube.Mesh->SetPoints(points);
  tube.Mesh->SetPolys(polys);
  tube.View = lumen::mesh::ViewTriangles(tube.Mesh, tube.Storage);
  tube.Points = vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0);
  tube.Indices.assign(
    tube.View.Connectivity, tube.View.Connectivity + 3 * tube.View.NumberOfTriangles);
  tube.FloatPoints.assign(tube.Points, tube.Points + 3 * tube.View.NumberOfPoints);
  return tube;
}

void SetCounters(benchmark::State& state, const Tube& tube)
{
  state.counters["triangles"] = static_cast<double>(tube.View.NumberOfTriangles);
  state.counters["triangles_per_s"] =
    benchmark::Counter(static_cast<double>(tube.View.NumberOfTriangles),
      benchmark::Counter::kIsIterationInvariantRate);
}

double MeshBytes(const Tube& tube)
{
  return static_cast<double>(tube.Mesh->GetActualMemorySize()) * 1024.0;
}

// The dual graph's own arrays (not the builder's working buffers).
double GraphBytes(const lumen::mesh::DualGraph& graph)
{
  double bytes = static_cast<double>(graph.EdgeNeighbor.capacity() * sizeof(std::int32_t) +
    (graph.BoundaryEdges.capacity() + graph.NonManifoldEdges.capacity()) *
      sizeof(lumen::mesh::MeshEdge));
  for (const auto& around : graph.NonManifoldTriangles)
  {
    bytes += static_cast<double>(around.capacity() * sizeof(vtkIdType));
  }
  return bytes;
}

/// Runs `body` with VTK's SMP pool (the two halves of the dual graph and of the mapping) limited
/// to `threads`; 0 leaves every core.
template <class Body>
void WithThreads(int64_t threads, Body&& body)
{
  if (threads <= 0)
  {
    body();
    return;
  }
  vtkSMPTools::LocalScope(vtkSMPTools::Config(static_cast<int>(threads)), body);
}

/// Algorithm 1's neighbour sets of the tube, the answer every dual graph is checked against.
const lumen::test::NeighborSets& ReferenceNeighbors(const Tube& tube)
{
  static std::map<const Tube*, lumen::test::NeighborSets> cache;
  auto found = cache.find(&tube);
  if (found == cache.end())
  {
    found =
      cache
        .emplace(&tube, lumen::test::ToNeighborSets(lumen::test::BuildDualGraphFaithful(tube.View)))
        .first;
  }
  return found->second;
}

void CheckGraph(
  benchmark::State& state, const Tube& tube, const lumen::test::NeighborSets& sets, const char* who)
{
  lumen::bench::Require(state, sets == ReferenceNeighbors(tube),
    std::string(who) + ": its dual graph differs from Algorithm 1's");
}

// Fresh: a new graph every time (allocated, first-touched), as a user's first call pays it.
void BM_DualGraphFast(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  lumen::mesh::DualGraph graph;
  WithThreads(state.range(1),
    [&]
    {
      for (auto _ : state)
      {
        graph = lumen::mesh::BuildDualGraph(tube.View);
        benchmark::DoNotOptimize(graph.EdgeNeighbor.data());
      }
    });
  CheckGraph(state, tube, lumen::test::ToNeighborSets(graph), "Lumen (fresh)");
  SetCounters(state, tube);
}

// Reused: the builder keeps its buffers between iterations, as when the graph is rebuilt.
void BM_DualGraphFastReused(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  lumen::mesh::DualGraphBuilder builder;
  builder.Build(tube.View); // first touch of the buffers outside the timing
  WithThreads(state.range(1),
    [&]
    {
      for (auto _ : state)
      {
        const auto& graph = builder.Build(tube.View);
        benchmark::DoNotOptimize(graph.EdgeNeighbor.data());
      }
    });
  CheckGraph(state, tube, lumen::test::ToNeighborSets(builder.GetGraph()), "Lumen (reused)");
  SetCounters(state, tube);
  // Everything the builder holds (graph and buffers) over the mesh's own memory.
  state.counters["extra_memory_ratio"] =
    static_cast<double>(builder.GetMemorySize()) / MeshBytes(tube);
}

void BM_DualGraphFaithful(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  lumen::test::DualGraphEdgeList graph;
  for (auto _ : state)
  {
    graph = lumen::test::BuildDualGraphFaithful(tube.View);
    benchmark::DoNotOptimize(graph.Edges.data());
  }
  // Checked against Lumen's graph (the reference is Algorithm 1's own).
  lumen::bench::Require(state,
    lumen::test::ToNeighborSets(graph) ==
      lumen::test::ToNeighborSets(lumen::mesh::BuildDualGraph(tube.View)),
    "Algorithm 1: its dual graph differs from Lumen's");
  SetCounters(state, tube);
}

void BM_DualGraphVtkEdgeNeighbors(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  lumen::mesh::DualGraph graph;
  for (auto _ : state)
  {
    graph = lumen::test::BuildDualGraphVtk(tube.Mesh);
    benchmark::DoNotOptimize(graph.EdgeNeighbor.data());
  }
  CheckGraph(state, tube, lumen::test::ToNeighborSets(graph), "VTK edge neighbours");
  SetCounters(state, tube);
}

/// meshoptimizer's answer read as edge neighbours: for edge k of triangle t it gives the vertex
/// of the triangle across that edge that is not on it (or the edge's first vertex on a boundary).
/// Compares, edge by edge, with the third corner of Lumen's neighbour across the same edge.
bool SameAsMeshopt(const Tube& tube, const lumen::mesh::DualGraph& graph,
  const std::vector<unsigned int>& adjacency, size_t& differing)
{
  differing = 0;
  const vtkIdType* c = tube.View.Connectivity;
  for (vtkIdType t = 0; t < tube.View.NumberOfTriangles; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t n = graph.EdgeNeighbor[3 * t + k];
      const vtkIdType a = c[3 * t + k];
      const vtkIdType b = c[3 * t + (k + 1) % 3];
      vtkIdType expected = a; // meshoptimizer marks a boundary edge with its first vertex
      if (n >= 0)
      {
        for (int j = 0; j < 3; ++j)
        {
          const vtkIdType v = c[3 * n + j];
          if (v != a && v != b)
          {
            expected = v;
          }
        }
      }
      differing += adjacency[6 * t + 2 * k + 1] != static_cast<unsigned int>(expected);
    }
  }
  return differing == 0;
}

void BM_DualGraphMeshopt(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  std::vector<unsigned int> adjacency(2 * tube.Indices.size());
  for (auto _ : state)
  {
    meshopt_generateAdjacencyIndexBuffer(adjacency.data(), tube.Indices.data(), tube.Indices.size(),
      tube.FloatPoints.data(), static_cast<size_t>(tube.View.NumberOfPoints), 3 * sizeof(float));
    benchmark::DoNotOptimize(adjacency.data());
  }
  size_t differing = 0;
  const bool same =
    SameAsMeshopt(tube, lumen::mesh::BuildDualGraph(tube.View), adjacency, differing);
  lumen::bench::Require(state, same,
    "meshopt_generateAdjacencyIndexBuffer: " + std::to_string(differing) +
      " edges with another neighbour than Lumen's");
  SetCounters(state, tube);
}

/// The mapping with the default parameters, made once per tube: the answer every mapping of the
/// same tube is checked against (the result does not depend on threads or buffer reuse).
const lumen::texture::LappedTextureResult& ReferenceMapping(const Tube& tube)
{
  static std::map<const Tube*, lumen::texture::LappedTextureResult> cache;
  auto found = cache.find(&tube);
  if (found == cache.end())
  {
    const auto graph = lumen::mesh::BuildDualGraph(tube.View);
    found = cache
              .emplace(&tube,
                lumen::texture::ComputeLappedTexture(
                  tube.Points, tube.View, graph, lumen::texture::LappedTextureParameters()))
              .first;
  }
  return found->second;
}

void CheckMapping(benchmark::State& state, const Tube& tube,
  const lumen::texture::LappedTextureResult& result, const char* who)
{
  const auto& reference = ReferenceMapping(tube);
  lumen::bench::Require(state,
    result.PatchOfTriangle == reference.PatchOfTriangle &&
      result.PointTCoords == reference.PointTCoords,
    std::string(who) + ": its patches or texture coordinates differ from the reference mapping's");
}

// Reused: the mapper keeps its result and working buffers between iterations; the dual graph is
// built once (it has its own benchmarks above).
void BM_LappedTexture(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  lumen::texture::LappedTextureParameters parameters;
  parameters.DeferOverlapTest = state.range(1) != 0;
  const auto graph = lumen::mesh::BuildDualGraph(tube.View);
  lumen::texture::LappedTextureMapper mapper;
  mapper.Map(tube.Points, tube.View, graph, parameters);
  WithThreads(state.range(2),
    [&]
    {
      for (auto _ : state)
      {
        const auto& result = mapper.Map(tube.Points, tube.View, graph, parameters);
        benchmark::DoNotOptimize(result.PointTCoords.data());
      }
    });
  const auto& result = mapper.GetResult();
  CheckMapping(state, tube, result,
    parameters.DeferOverlapTest ? "Lumen (reused)" : "the overlap test at every step");
  SetCounters(state, tube);
  state.counters["coverage"] = result.Coverage();
  state.counters["flipped"] = static_cast<double>(result.FlippedTriangles);
  state.counters["patches"] = static_cast<double>(result.Patches.size());
  state.counters["angle_p95"] = result.Distortion.AngleP95;
  // Everything the mapper holds (result and buffers) over the mesh's own memory, and the same
  // with the dual graph the mapping needs.
  state.counters["extra_memory_ratio"] =
    static_cast<double>(mapper.GetMemorySize()) / MeshBytes(tube);
  state.counters["extra_memory_ratio_with_graph"] =
    static_cast<double>(mapper.GetMemorySize() + GraphBytes(graph)) / MeshBytes(tube);
}

// Fresh: a new result every time, as a one-off `lumen texture` run pays it.
void BM_LappedTextureCold(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  const lumen::texture::LappedTextureParameters parameters;
  const auto graph = lumen::mesh::BuildDualGraph(tube.View);
  lumen::texture::LappedTextureResult result;
  WithThreads(state.range(1),
    [&]
    {
      for (auto _ : state)
      {
        result = lumen::texture::ComputeLappedTexture(tube.Points, tube.View, graph, parameters);
        benchmark::DoNotOptimize(result.PointTCoords.data());
      }
    });
  CheckMapping(state, tube, result, "Lumen (fresh)");
  SetCounters(state, tube);
}

/// Each size on one thread and on all cores (threads:0).
void SizesAndThreads(benchmark::internal::Benchmark* b)
{
  b->ArgNames({ "", "threads" });
  for (int64_t size : { 2560, 667900, 4007400 })
  {
    b->Args({ size, 1 });
    b->Args({ size, 0 });
  }
}

} // namespace

BENCHMARK(BM_DualGraphFast)->Apply(SizesAndThreads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DualGraphFastReused)
  ->Apply(SizesAndThreads)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_DualGraphFaithful)
  ->Arg(2560)
  ->Arg(667900)
  ->Arg(4007400)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_DualGraphVtkEdgeNeighbors)
  ->Arg(2560)
  ->Arg(667900)
  ->Arg(4007400)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_DualGraphMeshopt)
  ->Arg(2560)
  ->Arg(667900)
  ->Arg(4007400)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
// The mapping grows two halves of a large mesh at once: its CPU column is the whole process's
// (both threads), not the calling thread's.
// Second argument: the overlap test deferred to each finished patch (1, the default) or run at
// every step (0, the same patches); third: the threads (0: all cores).
BENCHMARK(BM_LappedTexture)
  ->ArgNames({ "", "deferred", "threads" })
  ->Args({ 2560, 1, 1 })
  ->Args({ 667900, 1, 0 })
  ->Args({ 4007400, 1, 1 })
  ->Args({ 4007400, 1, 2 })
  ->Args({ 4007400, 0, 2 })
  ->Unit(benchmark::kMillisecond)
  ->MeasureProcessCPUTime()
  ->UseRealTime();
BENCHMARK(BM_LappedTextureCold)
  ->ArgNames({ "", "threads" })
  ->Args({ 2560, 1 })
  ->Args({ 667900, 0 })
  ->Args({ 4007400, 1 })
  ->Args({ 4007400, 2 })
  ->Unit(benchmark::kMillisecond)
  ->MeasureProcessCPUTime()
  ->UseRealTime();

LUMEN_BENCHMARK_MAIN();
