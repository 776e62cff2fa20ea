// The texture stage against its peers, in the same run, on tube meshes of the report's Table 6.1
// sizes (2,560, 667,900 and 4,007,400 triangles): the fast dual graph vs the report's
// Algorithm 1 (sorted triplets) vs VTK's edge neighbours (BuildLinks + GetCellEdgeNeighbors), and
// the lapped texture mapping (Algorithm 2). Counters: triangles, coverage, flipped triangles and
// the working memory over the mesh's own.
#include "lumenDualGraph.h"
#include "lumenDualGraphPeers.h"
#include "lumenLappedTexture.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

namespace
{

// A tube of around x along quads (two triangles each), radius 10 mm, 1 mm rings.
struct Tube
{
  vtkSmartPointer<vtkPolyData> Mesh;
  std::vector<vtkIdType> Storage;
  lumen::mesh::TriangleMesh View;
  const double* Points = nullptr;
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

void BM_DualGraphFast(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  for (auto _ : state)
  {
    auto graph = lumen::mesh::BuildDualGraph(tube.View);
    benchmark::DoNotOptimize(graph.EdgeNeighbor.data());
  }
  SetCounters(state, tube);
}

// Warm: the builder keeps its buffers between iterations, as when the graph is rebuilt.
void BM_DualGraphFastReused(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  lumen::mesh::DualGraphBuilder builder;
  builder.Build(tube.View); // first touch of the buffers outside the timing
  for (auto _ : state)
  {
    const auto& graph = builder.Build(tube.View);
    benchmark::DoNotOptimize(graph.EdgeNeighbor.data());
  }
  SetCounters(state, tube);
  // Everything the builder holds (graph and buffers) over the mesh's own memory.
  state.counters["extra_memory_ratio"] =
    static_cast<double>(builder.GetMemorySize()) / MeshBytes(tube);
}

void BM_DualGraphFaithful(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  for (auto _ : state)
  {
    auto graph = lumen::test::BuildDualGraphFaithful(tube.View);
    benchmark::DoNotOptimize(graph.Edges.data());
  }
  SetCounters(state, tube);
}

void BM_DualGraphVtkEdgeNeighbors(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  for (auto _ : state)
  {
    auto graph = lumen::test::BuildDualGraphVtk(tube.Mesh);
    benchmark::DoNotOptimize(graph.EdgeNeighbor.data());
  }
  SetCounters(state, tube);
}

// Warm: the mapper keeps its result and working buffers between iterations; the dual graph is
// built once (it has its own benchmark above).
void BM_LappedTexture(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  lumen::texture::LappedTextureParameters parameters;
  parameters.DeferOverlapTest = state.range(1) != 0;
  const auto graph = lumen::mesh::BuildDualGraph(tube.View);
  lumen::texture::LappedTextureMapper mapper;
  mapper.Map(tube.Points, tube.View, graph, parameters);
  for (auto _ : state)
  {
    const auto& result = mapper.Map(tube.Points, tube.View, graph, parameters);
    benchmark::DoNotOptimize(result.PointTCoords.data());
  }
  const auto& result = mapper.GetResult();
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

// Cold: a fresh result every time, as a one-off `lumen texture` run pays it.
void BM_LappedTextureCold(benchmark::State& state)
{
  const Tube& tube = GetTube(state.range(0));
  const lumen::texture::LappedTextureParameters parameters;
  const auto graph = lumen::mesh::BuildDualGraph(tube.View);
  for (auto _ : state)
  {
    auto result = lumen::texture::ComputeLappedTexture(tube.Points, tube.View, graph, parameters);
    benchmark::DoNotOptimize(result.PointTCoords.data());
  }
  SetCounters(state, tube);
}

} // namespace

BENCHMARK(BM_DualGraphFast)
  ->Arg(2560)
  ->Arg(667900)
  ->Arg(4007400)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_DualGraphFastReused)
  ->Arg(2560)
  ->Arg(667900)
  ->Arg(4007400)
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
// The mapping grows two halves of a large mesh at once: its CPU column is the whole process's
// (both threads), not the calling thread's.
// Second argument: the overlap test deferred to each finished patch (1, the default) or run at
// every step (0, the same patches).
BENCHMARK(BM_LappedTexture)
  ->ArgNames({ "", "deferred" })
  ->Args({ 2560, 1 })
  ->Args({ 667900, 1 })
  ->Args({ 4007400, 1 })
  ->Args({ 4007400, 0 })
  ->Unit(benchmark::kMillisecond)
  ->MeasureProcessCPUTime()
  ->UseRealTime();

BENCHMARK(BM_LappedTextureCold)
  ->Arg(2560)
  ->Arg(667900)
  ->Arg(4007400)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

BENCHMARK_MAIN();
