// Coverage per frame by the two visibility methods side by side, and the unfolded view, on the
// medium phantom's surface and walk-through (generated with the pipeline, or read when given as
// `BenchmarkCoverage --surface surface.vtp --path path.vtp`). The medium surface is also
// subdivided once (each triangle into four, the same shape) to reach the report's scale of
// 667,900 triangles. Run under `xvfb-run -a` (the depth-buffer method renders offscreen) with
// `--benchmark_repetitions=5 --benchmark_report_aggregates_only=true` for the medians.
#include "lumenCoverage.h"
#include "lumenMeshIO.h"
#include "lumenOffscreenWindow.h"
#include "lumenPipeline.h"
#include "lumenRayCaster.h"
#include "lumenUnfoldedView.h"

#include <vtkLinearSubdivisionFilter.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>

#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <string>

namespace
{
std::string SurfaceFile;
std::string PathFile;

struct Scene
{
  vtkSmartPointer<vtkPolyData> Surface;
  vtkSmartPointer<vtkPolyData> Subdivided;
  vtkSmartPointer<vtkPolyData> Path;
};

const Scene& GetScene()
{
  static const Scene scene = []
  {
    Scene s;
    if (!SurfaceFile.empty() && !PathFile.empty())
    {
      s.Surface = lumen::io::ReadMesh(SurfaceFile);
      s.Path = lumen::io::ReadMesh(PathFile);
    }
    else
    {
      lumen::pipeline::RunParameters parameters;
      parameters.Phantom.Size = "medium";
      parameters.Texture.Enabled = false;
      lumen::pipeline::RunResult result = lumen::pipeline::ExecuteRun(parameters);
      s.Surface = result.Surface.Mesh;
      s.Path = result.Path.Path;
    }
    vtkNew<vtkLinearSubdivisionFilter> subdivide;
    subdivide->SetInputData(s.Surface);
    subdivide->SetNumberOfSubdivisions(1);
    subdivide->Update();
    s.Subdivided = subdivide->GetOutput();
    return s;
  }();
  return scene;
}

enum Mesh
{
  Medium = 0,
  Subdivided = 1
};

vtkPolyData* SurfaceOf(int mesh)
{
  return mesh == Medium ? GetScene().Surface.Get() : GetScene().Subdivided.Get();
}

/// Sets `coverage` to `method`, with the small offscreen window the depth buffer renders into
/// (returned, to be kept for as long as the coverage is used).
vtkSmartPointer<vtkRenderWindow> UseMethod(
  lumen::rendering::Coverage& coverage, lumen::rendering::VisibilityMethod method)
{
  vtkSmartPointer<vtkRenderWindow> window;
  if (method == lumen::rendering::VisibilityMethod::DepthBuffer)
  {
    window = lumen::test::NewOffscreenWindow(64, 64);
    coverage.SetRenderWindow(window);
  }
  coverage.SetMethod(method);
  return window;
}

/// The fly-through one way along the walk-through, Update(pose) at every sample from nothing
/// seen: one iteration is the whole walk, the counter "frame" the time per pose (s). The ray
/// cast casts only to triangles not seen yet, the depth buffer renders and reads back every frame.
/// (Timing single frames instead would weigh the first views, where everything is new, by how
/// many iterations the library chose.)
void BM_CoverageWalkFrame(benchmark::State& state)
{
  const auto method = static_cast<lumen::rendering::VisibilityMethod>(state.range(0));
  vtkPolyData* surface = SurfaceOf(static_cast<int>(state.range(1)));
  lumen::rendering::Coverage coverage(surface);
  const vtkSmartPointer<vtkRenderWindow> window = UseMethod(coverage, method);
  const auto poses =
    lumen::rendering::PathPoses(GetScene().Path, lumen::rendering::PathDirection::Forward);
  coverage.Update(poses.front()); // builds the locators, uploads the buffers
  for (auto _ : state)
  {
    state.PauseTiming();
    coverage.Reset();
    state.ResumeTiming();
    for (const auto& pose : poses)
    {
      benchmark::DoNotOptimize(coverage.Update(pose));
    }
  }
  state.counters["triangles"] = static_cast<double>(surface->GetNumberOfPolys());
  state.counters["frame"] = benchmark::Counter(static_cast<double>(poses.size()),
    benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["seen"] = coverage.GetFigures().AreaFraction();
}

/// One pose's whole visible set (Visible: every candidate tested, nothing skipped).
void BM_CoverageVisible(benchmark::State& state)
{
  const auto method = static_cast<lumen::rendering::VisibilityMethod>(state.range(0));
  vtkPolyData* surface = SurfaceOf(static_cast<int>(state.range(1)));
  lumen::rendering::Coverage coverage(surface);
  const vtkSmartPointer<vtkRenderWindow> window = UseMethod(coverage, method);
  const auto poses =
    lumen::rendering::PathPoses(GetScene().Path, lumen::rendering::PathDirection::Forward);
  coverage.Visible(poses.front());
  size_t next = 0;
  size_t visible = 0;
  for (auto _ : state)
  {
    // Every 7th sample: different views, the same ones for both methods.
    visible += coverage.Visible(poses[next]).size();
    next = (next + 7) % poses.size();
  }
  state.counters["triangles"] = static_cast<double>(surface->GetNumberOfPolys());
  state.counters["visible"] =
    benchmark::Counter(static_cast<double>(visible), benchmark::Counter::kAvgIterations);
}

/// The unfolded view of the walk-through (360 angles x every sample) with the ray caster's
/// locators built before (as the viewer keeps them); BuildLocators: the same including them.
void BM_UnfoldedView(benchmark::State& state)
{
  const bool buildLocators = state.range(0) != 0;
  vtkPolyData* surface = GetScene().Surface;
  auto caster = std::make_unique<lumen::rendering::RayCaster>(surface);
  lumen::rendering::ComputeUnfoldedView(*caster, surface, GetScene().Path);
  for (auto _ : state)
  {
    if (buildLocators)
    {
      caster = std::make_unique<lumen::rendering::RayCaster>(surface);
    }
    benchmark::DoNotOptimize(
      lumen::rendering::ComputeUnfoldedView(*caster, surface, GetScene().Path).Image.Get());
  }
  state.counters["texels"] = 360.0 * GetScene().Path->GetNumberOfPoints();
  state.counters["triangles"] = static_cast<double>(surface->GetNumberOfPolys());
}
} // namespace

BENCHMARK(BM_CoverageWalkFrame)
  ->ArgNames({ "method", "mesh" })
  ->ArgsProduct({ { 0, 1 }, { Medium, Subdivided } })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_CoverageVisible)
  ->ArgNames({ "method", "mesh" })
  ->ArgsProduct({ { 0, 1 }, { Medium, Subdivided } })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_UnfoldedView)
  ->ArgName("build_locators")
  ->Arg(0)
  ->Arg(1)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

int main(int argc, char** argv)
{
  // --surface FILE --path FILE (e.g. a `lumen run` folder's surface.vtp and path.vtp).
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i)
  {
    if ((std::strcmp(argv[i], "--surface") == 0 || std::strcmp(argv[i], "--path") == 0) &&
      i + 1 < argc)
    {
      (std::strcmp(argv[i], "--surface") == 0 ? SurfaceFile : PathFile) = argv[i + 1];
      ++i;
      continue;
    }
    rest.push_back(argv[i]);
  }
  if (SurfaceFile.empty() != PathFile.empty())
  {
    std::cerr << "BenchmarkCoverage: give both --surface and --path, or neither\n";
    return 2;
  }
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
