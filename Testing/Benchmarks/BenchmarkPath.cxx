// Slice centroids and the spline fit, Lumen beside its VTK peers in one run: 200 adaptive planes
// with centroids on a 4M-triangle helical tube (the index is built once, as vtkLumenSliceCentroids
// does per update; its build is measured on its own), against cutting the same 200 planes one by
// one with vtkCutter and with vtkPlaneCutter; and the least-squares B-spline fit of 500 centroids.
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

#include <cmath>
#include <memory>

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
  std::unique_ptr<lumen::path::MeshSliceIndex> Index;
  std::vector<lumen::path::SliceCentroid> Centroids; // Lumen's 200 planes, reused by the peers
  double Spacing = 0.0;
};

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
    x.Index = std::make_unique<lumen::path::MeshSliceIndex>(x.Points, x.Triangles);
    const double length = 2 * M_PI * std::hypot(HelixA, HelixB);
    x.Spacing = 0.9 * length / Planes;
    return x;
  }();
  return f;
}

std::vector<lumen::path::SliceCentroid> LumenMarch(const Fixture& f)
{
  lumen::path::CentroidOptions options;
  options.Spacing = f.Spacing;
  options.MaximumNumberOfPlanes = Planes;
  lumen::path::CentroidReport report;
  const Eigen::Vector3d start = lumen::test::Helix(HelixA, HelixB)(0.2);
  const Eigen::Vector3d next = lumen::test::Helix(HelixA, HelixB)(0.2001);
  return lumen::path::AdaptiveCentroids(
    *f.Index, start, (next - start).normalized(), true, options, report);
}

void BM_LumenAdaptive200Planes(benchmark::State& state)
{
  Fixture& f = GetFixture();
  for (auto _ : state)
  {
    auto centroids = LumenMarch(f);
    benchmark::DoNotOptimize(centroids.data());
    f.Centroids = centroids;
  }
  state.counters["centroids"] = static_cast<double>(f.Centroids.size());
  state.counters["triangles"] = static_cast<double>(f.Triangles.size());
}
BENCHMARK(BM_LumenAdaptive200Planes)
  ->Unit(benchmark::kMillisecond)
  ->Repetitions(5)
  ->ReportAggregatesOnly(true);

void BM_LumenIndexBuild(benchmark::State& state)
{
  Fixture& f = GetFixture();
  for (auto _ : state)
  {
    lumen::path::MeshSliceIndex index(f.Points, f.Triangles);
    benchmark::DoNotOptimize(&index);
  }
}
BENCHMARK(BM_LumenIndexBuild)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1)
  ->Repetitions(3)
  ->ReportAggregatesOnly(true);

template <class Cutter>
void CutOneByOne(benchmark::State& state)
{
  Fixture& f = GetFixture();
  if (f.Centroids.empty())
  {
    f.Centroids = LumenMarch(f);
  }
  for (auto _ : state)
  {
    double sum = 0.0;
    for (const auto& c : f.Centroids)
    {
      vtkNew<vtkPlane> plane;
      plane->SetOrigin(c.Point.data());
      plane->SetNormal(c.Normal.data());
      vtkNew<Cutter> cutter;
      cutter->SetInputData(f.Mesh);
      cutter->SetCutFunction(plane);
      cutter->Update();
      // The peer's centroid: the mean of its cut points (it has no loops to choose from).
      vtkDataSet* out = vtkDataSet::SafeDownCast(cutter->GetOutputDataObject(0));
      sum += out ? static_cast<double>(out->GetNumberOfPoints()) : 0.0;
    }
    benchmark::DoNotOptimize(sum);
  }
}

void BM_VtkCutter200Planes(benchmark::State& state)
{
  CutOneByOne<vtkCutter>(state);
}
BENCHMARK(BM_VtkCutter200Planes)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1)
  ->Repetitions(3)
  ->ReportAggregatesOnly(true);

void BM_VtkPlaneCutter200Planes(benchmark::State& state)
{
  Fixture& f = GetFixture();
  if (f.Centroids.empty())
  {
    f.Centroids = LumenMarch(f);
  }
  for (auto _ : state)
  {
    double sum = 0.0;
    for (const auto& c : f.Centroids)
    {
      vtkNew<vtkPlane> plane;
      plane->SetOrigin(c.Point.data());
      plane->SetNormal(c.Normal.data());
      vtkNew<vtkPlaneCutter> cutter;
      cutter->SetInputData(f.Mesh);
      cutter->SetPlane(plane);
      cutter->Update();
      vtkDataObject* out = cutter->GetOutputDataObject(0);
      sum += out ? static_cast<double>(out->GetNumberOfElements(vtkDataObject::POINT)) : 0.0;
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_VtkPlaneCutter200Planes)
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
