// What the topology check (lumenMeshTopology.h: components, boundary loops, winding) adds to
// reading a mesh, on a closed helical tube of 4,000,000 triangles (argument 2000 rings) or
// 668,000 (1000 rings), written once as Lumen writes a VTP (lumen::io::WriteMesh):
// - BM_ReadMesh: lumen::io::ReadMesh of that file (the peer: what every command pays already);
// - BM_DescribeTopology: mesh::DescribeTopology of the mesh read, which must find one component,
//   no boundary loop and no inconsistent edge, and the same component count as
//   vtkPolyDataConnectivityFilter (checked once, not timed).
// - BM_CheckSurfaceMesh: mesh::CheckSurfaceMesh, which `lumen path` and `lumen texture` run on the
//   mesh read (NaN points, duplicate and zero-area triangles, the dual graph for non-manifold
//   edges, and the topology on that graph);
// - BM_TopologyOnGraph: the topology alone on a dual graph already built, the share of it that
//   CheckSurfaceMesh adds.
// BM_DescribeTopology / BM_ReadMesh is what the check adds to `lumen info`, `convert`, `coverage`,
// `render` and `evaluate`; BM_TopologyOnGraph / (BM_ReadMesh + BM_CheckSurfaceMesh) what it adds
// to reading in `lumen path` and `lumen texture`.
#include "lumenBenchmarkCheck.h"
#include "lumenDualGraph.h"
#include "lumenMeshCheck.h"
#include "lumenMeshIO.h"
#include "lumenMeshTopology.h"
#include "lumenTubeMesh.h"

#include <benchmark/benchmark.h>

#include <vtkPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>

#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>

namespace
{
namespace fs = std::filesystem;

/// The tube's file, written on first use and removed at exit.
const fs::path& TubeFile(int rings)
{
  struct Files
  {
    std::map<int, fs::path> Paths;
    ~Files()
    {
      for (const auto& [rings, path] : this->Paths)
      {
        std::error_code ec;
        fs::remove(path, ec);
      }
    }
  };
  static Files files;
  auto found = files.Paths.find(rings);
  if (found != files.Paths.end())
  {
    return found->second;
  }
  const fs::path path = fs::temp_directory_path() /
    ("lumen-bench-tube-" + std::to_string(rings) + "-" + std::to_string(getpid()) + ".vtp");
  lumen::io::WriteMesh(lumen::test::MakeTube(lumen::test::Helix(30.0, 15.0), 0.0, 2 * M_PI, rings,
                         rings >= 2000 ? 1000 : 334, 10.0),
    path);
  return files.Paths[rings] = path;
}

void BM_ReadMesh(benchmark::State& state)
{
  const fs::path& file = TubeFile(static_cast<int>(state.range(0)));
  vtkIdType triangles = 0;
  for (auto _ : state)
  {
    vtkSmartPointer<vtkPolyData> mesh = lumen::io::ReadMesh(file);
    triangles = mesh->GetNumberOfPolys();
    benchmark::DoNotOptimize(mesh.Get());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

void BM_DescribeTopology(benchmark::State& state)
{
  vtkSmartPointer<vtkPolyData> mesh =
    lumen::io::ReadMesh(TubeFile(static_cast<int>(state.range(0))));
  lumen::mesh::MeshTopology topology;
  for (auto _ : state)
  {
    topology = lumen::mesh::DescribeTopology(mesh);
    benchmark::DoNotOptimize(topology.Components.data());
  }
  vtkNew<vtkPolyDataConnectivityFilter> peer;
  peer->SetInputData(mesh);
  peer->SetExtractionModeToAllRegions();
  peer->Update();
  lumen::bench::RequireEqualCounts(state, static_cast<double>(topology.Components.size()),
    peer->GetNumberOfExtractedRegions(), "components (Lumen, vtkPolyDataConnectivityFilter)");
  lumen::bench::Require(state,
    topology.BoundaryLoops.empty() && topology.InconsistentEdges == 0 &&
      topology.Components.size() == 1 &&
      topology.Components[0].Triangles == mesh->GetNumberOfPolys(),
    "the closed tube is not one closed, consistently wound component");
  state.counters["triangles"] = static_cast<double>(mesh->GetNumberOfPolys());
}

void BM_CheckSurfaceMesh(benchmark::State& state)
{
  vtkSmartPointer<vtkPolyData> mesh =
    lumen::io::ReadMesh(TubeFile(static_cast<int>(state.range(0))));
  lumen::mesh::MeshCheckReport report;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(lumen::mesh::CheckSurfaceMesh(mesh, "tube.vtp", &report).Get());
  }
  lumen::bench::Require(state, report.Warnings.empty(), "the closed tube has mesh warnings");
}

void BM_TopologyOnGraph(benchmark::State& state)
{
  vtkSmartPointer<vtkPolyData> mesh =
    lumen::io::ReadMesh(TubeFile(static_cast<int>(state.range(0))));
  std::vector<vtkIdType> storage;
  const lumen::mesh::TriangleMesh view = lumen::mesh::ViewTriangles(mesh, storage);
  const lumen::mesh::DualGraph graph = lumen::mesh::BuildDualGraph(view);
  lumen::mesh::MeshTopology topology;
  for (auto _ : state)
  {
    topology = lumen::mesh::DescribeTopology(mesh, view, graph);
    benchmark::DoNotOptimize(topology.Components.data());
  }
  lumen::bench::Require(state, topology.Components.size() == 1 && topology.BoundaryLoops.empty(),
    "the closed tube is not one closed component");
}

void Tubes(benchmark::internal::Benchmark* b)
{
  b->ArgName("rings")->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(BM_ReadMesh)->Apply(Tubes)->Iterations(5)->Repetitions(5);
BENCHMARK(BM_DescribeTopology)->Apply(Tubes)->Iterations(5)->Repetitions(5);
BENCHMARK(BM_CheckSurfaceMesh)->Apply(Tubes)->Iterations(5)->Repetitions(5);
BENCHMARK(BM_TopologyOnGraph)->Apply(Tubes)->Iterations(5)->Repetitions(5);

LUMEN_BENCHMARK_MAIN();
