// Slice centroids and the spline fit, Lumen beside its VTK peers in one run, on a 4M-triangle
// helical tube:
// - BM_LumenAdaptive200Planes: 200 adaptive planes with centroids on the index that
//   vtkLumenSliceCentroids builds (the march): each plane's contour is traced from the last one
//   through edge neighbours, and the few planes the trace cannot follow (the first, the one past
//   the end) are cut through the bounding-box hierarchy;
// - BM_LumenCut200Planes: the same march with every contour cut through the hierarchy (no edge
//   neighbours); it reports how far its centroids are from the traced march's;
// - BM_LumenIndexBuild: the hierarchy and the edge neighbours (Lumen::Texture's dual graph), built
//   once per update (the mesh is moved in, as the filter does; the copy made for each repetition
//   is not timed);
// - BM_LumenAdaptive200PlanesWithIndex: both;
// - BM_VtkCutter / BM_VtkPlaneCutter: the same planes cut one by one (one filter, its plane
//   moved). The peers take about half a second per plane on 4M triangles, so they cut 10 of the
//   200 planes (evenly spread): their time for all 200 is 20 x the time shown.
// - BM_LumenSplineFit500: the least-squares B-spline fit of 500 centroids.
#include "lumenBSpline.h"
#include "lumenCentroids.h"
#include "lumenPathMesh.h"
#include "lumenSlicing.h"
#include "lumenTubeMesh.h"

#include <benchmark/benchmark.h>

#include <vtkCutter.h>
#include <vtkPlane.h>
#include <vtkPlaneCutter.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>

namespace
{
constexpr double HelixA = 60.0;
constexpr double HelixB = 15.0;
constexpr int Planes = 200;

struct Fixture
{
  vtkSmartPointer<vtkPolyData> Mesh;
  std::vector<double> Points;
  std::vector<std::array<int, 3>> Triangles;
  std::unique_ptr<lumen::path::MeshSliceIndex> Index;   // hierarchy and edge neighbours
  std::unique_ptr<lumen::path::MeshSliceIndex> CutOnly; // hierarchy only
  std::vector<lumen::path::SliceCentroid> Centroids;    // Lumen's 200 planes, reused by the peers
  double Spacing = 0.0;
};

/// The filter's index of the mesh: the hierarchy, then the edge neighbours.
std::unique_ptr<lumen::path::MeshSliceIndex> BuildIndex(
  std::vector<double> points, std::vector<std::array<int, 3>> triangles)
{
  auto index =
    std::make_unique<lumen::path::MeshSliceIndex>(std::move(points), std::move(triangles));
  index->BuildAdjacency();
  return index;
}

Fixture& GetFixture()
{
  static Fixture f = []
  {
    Fixture x;
    // 2000 rings x 1000 sides x 2 = 4,000,000 triangles.
    x.Mesh =
      lumen::test::MakeTube(lumen::test::Helix(HelixA, HelixB), 0.0, 2 * M_PI, 2000, 1000, 10.0);
    size_t degenerate = 0;
    size_t other = 0;
    lumen::path::ExtractTriangles(x.Mesh, x.Points, x.Triangles, degenerate, other);
    x.Index = BuildIndex(x.Points, x.Triangles);
    x.CutOnly = std::make_unique<lumen::path::MeshSliceIndex>(x.Points, x.Triangles);
    const double length = 2 * M_PI * std::hypot(HelixA, HelixB);
    x.Spacing = 0.9 * length / Planes;
    return x;
  }();
  return f;
}

std::vector<lumen::path::SliceCentroid> LumenMarch(const lumen::path::MeshSliceIndex& index,
  const Fixture& f, int* cuts = nullptr, int* traced = nullptr)
{
  lumen::path::CentroidOptions options;
  options.Spacing = f.Spacing;
  options.MaximumNumberOfPlanes = Planes;
  lumen::path::CentroidReport report;
  const Eigen::Vector3d start = lumen::test::Helix(HelixA, HelixB)(0.2);
  const Eigen::Vector3d next = lumen::test::Helix(HelixA, HelixB)(0.2001);
  auto centroids = lumen::path::AdaptiveCentroids(
    index, start, (next - start).normalized(), true, options, report);
  if (cuts)
  {
    *cuts = report.Planes;
  }
  if (traced)
  {
    *traced = report.TracedPlanes;
  }
  return centroids;
}

/// Largest distance between two marches' centroids (infinite when their counts differ).
double LargestDifference(const std::vector<lumen::path::SliceCentroid>& a,
  const std::vector<lumen::path::SliceCentroid>& b)
{
  if (a.size() != b.size())
  {
    return std::numeric_limits<double>::infinity();
  }
  double largest = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
  {
    largest = std::max(largest, (a[i].Point - b[i].Point).norm());
  }
  return largest;
}

/// The march over `index`, with its counters.
void March(benchmark::State& state, const lumen::path::MeshSliceIndex& index,
  std::vector<lumen::path::SliceCentroid>& centroids)
{
  const Fixture& f = GetFixture();
  int cuts = 0;
  int traced = 0;
  for (auto _ : state)
  {
    centroids = LumenMarch(index, f, &cuts, &traced);
    benchmark::DoNotOptimize(centroids.data());
  }
  state.counters["centroids"] = static_cast<double>(centroids.size());
  state.counters["cuts"] = cuts;     // planes cut, with the re-oriented ones
  state.counters["traced"] = traced; // of the cuts, those traced (the others cut)
  state.counters["triangles"] = static_cast<double>(f.Triangles.size());
}

void BM_LumenAdaptive200Planes(benchmark::State& state)
{
  Fixture& f = GetFixture();
  March(state, *f.Index, f.Centroids);
}
BENCHMARK(BM_LumenAdaptive200Planes)
  ->Unit(benchmark::kMillisecond)
  ->Repetitions(5)
  ->ReportAggregatesOnly(true);

void BM_LumenCut200Planes(benchmark::State& state)
{
  Fixture& f = GetFixture();
  if (f.Centroids.empty())
  {
    f.Centroids = LumenMarch(*f.Index, f);
  }
  std::vector<lumen::path::SliceCentroid> centroids;
  March(state, *f.CutOnly, centroids);
  state.counters["max_difference_mm"] = LargestDifference(centroids, f.Centroids);
}
BENCHMARK(BM_LumenCut200Planes)
  ->Unit(benchmark::kMillisecond)
  ->Repetitions(5)
  ->ReportAggregatesOnly(true);

/// With `march`, the march on the index as well.
void IndexBuild(benchmark::State& state, bool march)
{
  Fixture& f = GetFixture();
  size_t count = 0;
  for (auto _ : state)
  {
    state.PauseTiming();
    std::vector<double> points = f.Points;
    std::vector<std::array<int, 3>> triangles = f.Triangles;
    state.ResumeTiming();
    const auto index = BuildIndex(std::move(points), std::move(triangles));
    if (march)
    {
      count = LumenMarch(*index, f).size();
    }
    benchmark::DoNotOptimize(index.get());
  }
  if (march)
  {
    state.counters["centroids"] = static_cast<double>(count);
  }
}

void BM_LumenIndexBuild(benchmark::State& state)
{
  IndexBuild(state, false);
}
BENCHMARK(BM_LumenIndexBuild)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1)
  ->Repetitions(5)
  ->ReportAggregatesOnly(true);

void BM_LumenAdaptive200PlanesWithIndex(benchmark::State& state)
{
  IndexBuild(state, true);
}
BENCHMARK(BM_LumenAdaptive200PlanesWithIndex)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1)
  ->Repetitions(5)
  ->ReportAggregatesOnly(true);

constexpr int PeerPlanes = 10;

/// The peer's plane: one of PeerPlanes of Lumen's planes, evenly spread over the march.
const lumen::path::SliceCentroid& PeerPlane(const Fixture& f, int i)
{
  return f.Centroids[static_cast<size_t>(i) * (f.Centroids.size() - 1) / (PeerPlanes - 1)];
}

template <class Cutter>
void CutOneByOne(benchmark::State& state)
{
  Fixture& f = GetFixture();
  if (f.Centroids.empty())
  {
    f.Centroids = LumenMarch(*f.Index, f);
  }
  vtkNew<vtkPlane> plane;
  vtkNew<Cutter> cutter;
  cutter->SetInputData(f.Mesh);
  if constexpr (std::is_same_v<Cutter, vtkPlaneCutter>)
  {
    cutter->SetPlane(plane);
  }
  else
  {
    cutter->SetCutFunction(plane);
  }
  double points = 0.0;
  for (auto _ : state)
  {
    points = 0.0;
    for (int i = 0; i < PeerPlanes; ++i)
    {
      const auto& c = PeerPlane(f, i);
      plane->SetOrigin(c.Point.data());
      plane->SetNormal(c.Normal.data());
      cutter->Update();
      // The peer's output points (it has no loops to choose from).
      vtkDataObject* out = cutter->GetOutputDataObject(0);
      points += out ? static_cast<double>(out->GetNumberOfElements(vtkDataObject::POINT)) : 0.0;
    }
    benchmark::DoNotOptimize(points);
  }
  state.counters["planes"] = PeerPlanes;
  state.counters["points"] = points;
}

void BM_VtkCutter10Of200Planes(benchmark::State& state)
{
  CutOneByOne<vtkCutter>(state);
}
BENCHMARK(BM_VtkCutter10Of200Planes)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1)
  ->Repetitions(3)
  ->ReportAggregatesOnly(true);

void BM_VtkPlaneCutter10Of200Planes(benchmark::State& state)
{
  CutOneByOne<vtkPlaneCutter>(state);
}
BENCHMARK(BM_VtkPlaneCutter10Of200Planes)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1)
  ->Repetitions(3)
  ->ReportAggregatesOnly(true);

void BM_LumenSplineFit500(benchmark::State& state)
{
  lumen::path::PointMatrix points(500, 3);
  for (int i = 0; i < 500; ++i)
  {
    const double t = 4 * M_PI * i / 499.0;
    points.row(i) << HelixA * std::cos(t) + 0.3 * std::sin(7 * t), HelixA * std::sin(t), HelixB * t;
  }
  for (auto _ : state)
  {
    const auto u = lumen::path::ChordLengthParameters(points);
    auto curve = lumen::path::FitBSpline(points, u, 3, 167);
    benchmark::DoNotOptimize(curve.Controls.data());
  }
}
BENCHMARK(BM_LumenSplineFit500)
  ->Unit(benchmark::kMicrosecond)
  ->Repetitions(5)
  ->ReportAggregatesOnly(true);
} // namespace

BENCHMARK_MAIN();
