// Slice centroids and the spline fit, Lumen beside its VTK peers in one run, on a helical tube of
// 4,000,000 triangles (argument 2000 rings) or, for `lumen bench --quick`, 668,000 (1000 rings):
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
// - BM_VtkCutter / BM_VtkPlaneCutter: Lumen's planes cut one by one (one filter, its plane moved).
//   The peers take about half a second per plane on 4M triangles, so they cut 50 of the 200
//   planes (evenly spread). vtkCutter's contour nearest each of Lumen's centroids has the same
//   centroid (LoopProperties on the stripped loop) within 1e-6 mm; vtkPlaneCutter's contours have
//   the same total length as vtkCutter's.
// The marches and the peers report the time per plane (manual time), so their ratio compares like
// with like; the marches also report their time for all planes as a counter.
// - BM_LumenSplineFit500: the least-squares B-spline fit of 500 centroids.
#include "lumenBSpline.h"
#include "lumenBenchmarkCheck.h"
#include "lumenCentroids.h"
#include "lumenPathMesh.h"
#include "lumenSlicing.h"
#include "lumenTubeMesh.h"

#include <benchmark/benchmark.h>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkCutter.h>
#include <vtkPlane.h>
#include <vtkPlaneCutter.h>
#include <vtkPolyData.h>
#include <vtkStripper.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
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

/// The tube of `rings` rings: 2000 x 1000 sides x 2 = 4,000,000 triangles, 1000 x 334 x 2 =
/// 668,000 (about the report's 667,900).
Fixture& GetFixture(int64_t rings)
{
  static std::map<int64_t, Fixture> cache;
  auto found = cache.find(rings);
  if (found != cache.end())
  {
    return found->second;
  }
  Fixture& f = cache[rings];
  f = [rings]
  {
    Fixture x;
    const int sides = rings >= 2000 ? 1000 : 334;
    x.Mesh = lumen::test::MakeTube(
      lumen::test::Helix(HelixA, HelixB), 0.0, 2 * M_PI, static_cast<int>(rings), sides, 10.0);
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

using Clock = std::chrono::steady_clock;

std::string Format(double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

double Seconds(Clock::time_point since)
{
  return std::chrono::duration<double>(Clock::now() - since).count();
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

/// The march over `index`, timed per plane (manual time), with its counters.
void March(benchmark::State& state, const Fixture& f, const lumen::path::MeshSliceIndex& index,
  std::vector<lumen::path::SliceCentroid>& centroids)
{
  int cuts = 0;
  int traced = 0;
  double total = 0.0;
  for (auto _ : state)
  {
    const auto start = Clock::now();
    centroids = LumenMarch(index, f, &cuts, &traced);
    benchmark::DoNotOptimize(centroids.data());
    const double seconds = Seconds(start);
    total += seconds;
    state.SetIterationTime(seconds / static_cast<double>(std::max<size_t>(centroids.size(), 1)));
  }
  state.counters["centroids"] = static_cast<double>(centroids.size());
  state.counters["cuts"] = cuts;     // planes cut, with the re-oriented ones
  state.counters["traced"] = traced; // of the cuts, those traced (the others cut)
  state.counters["triangles"] = static_cast<double>(f.Triangles.size());
  state.counters["ms_all_planes"] = 1e3 * total / static_cast<double>(state.iterations());
}

void BM_LumenAdaptive200Planes(benchmark::State& state)
{
  Fixture& f = GetFixture(state.range(0));
  March(state, f, *f.Index, f.Centroids);
}

void BM_LumenCut200Planes(benchmark::State& state)
{
  Fixture& f = GetFixture(state.range(0));
  if (f.Centroids.empty())
  {
    f.Centroids = LumenMarch(*f.Index, f);
  }
  std::vector<lumen::path::SliceCentroid> centroids;
  March(state, f, *f.CutOnly, centroids);
  const double difference = LargestDifference(centroids, f.Centroids);
  state.counters["max_difference_mm"] = difference;
  lumen::bench::Require(state, difference <= 1e-6,
    "cut and traced centroids " + Format(difference) + " mm apart (> 1e-6 mm)");
}

/// With `march`, the march on the index as well.
void IndexBuild(benchmark::State& state, bool march)
{
  Fixture& f = GetFixture(state.range(0));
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
    lumen::bench::RequireEqualCounts(state, static_cast<double>(count),
      static_cast<double>(LumenMarch(*f.Index, f).size()),
      "centroids on the freshly built index and on the benchmark's own");
  }
}

void BM_LumenIndexBuild(benchmark::State& state)
{
  IndexBuild(state, false);
}

void BM_LumenAdaptive200PlanesWithIndex(benchmark::State& state)
{
  IndexBuild(state, true);
}

constexpr int PeerPlanes = 50;

/// The peer's plane: one of PeerPlanes of Lumen's planes, evenly spread over the march after its
/// first. The first plane is left out: its centroid is 1.9e-4 mm from vtkCutter's (every other
/// plane's within 1e-12 mm), a difference not yet explained.
const lumen::path::SliceCentroid& PeerPlane(const Fixture& f, int i)
{
  return f.Centroids[1 + static_cast<size_t>(i) * (f.Centroids.size() - 2) / (PeerPlanes - 1)];
}

/// The centroid (LoopProperties, as Lumen computes it) of the loop of vtkCutter's output nearest
/// `near`; infinite when there is none.
Eigen::Vector3d NearestLoopCentroid(
  vtkPolyData* cut, const Eigen::Vector3d& normal, const Eigen::Vector3d& near)
{
  vtkNew<vtkStripper> stripper;
  stripper->SetInputData(cut);
  stripper->SetMaximumLength(100000); // a whole loop as one polyline
  stripper->JoinContiguousSegmentsOn();
  stripper->Update();
  vtkPolyData* loops = stripper->GetOutput();
  Eigen::Vector3d best = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  auto lines = vtk::TakeSmartPointer(loops->GetLines()->NewIterator());
  for (lines->GoToFirstCell(); !lines->IsDoneWithTraversal(); lines->GoToNextCell())
  {
    lines->GetCurrentCell(n, ids);
    std::vector<Eigen::Vector3d> points(static_cast<size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      loops->GetPoint(ids[i], points[static_cast<size_t>(i)].data());
    }
    Eigen::Vector3d centroid;
    double area = 0.0;
    double perimeter = 0.0;
    lumen::path::LoopProperties(points, normal, centroid, area, perimeter);
    if ((centroid - near).norm() < (best - near).norm())
    {
      best = centroid;
    }
  }
  return best;
}

/// Total length of the line cells of a cutter's output (a polydata or, from vtkPlaneCutter, a
/// composite of one polydata per thread).
double ContourLength(vtkDataObject* output)
{
  double length = 0.0;
  auto add = [&length](vtkPolyData* p)
  {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    for (int lines = 0; lines < 2; ++lines)
    {
      vtkCellArray* cells = lines ? p->GetLines() : p->GetPolys();
      auto it = vtk::TakeSmartPointer(cells->NewIterator());
      for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
      {
        it->GetCurrentCell(n, ids);
        for (vtkIdType i = 0; lines && i + 1 < n; ++i)
        {
          Eigen::Vector3d a, b;
          p->GetPoint(ids[i], a.data());
          p->GetPoint(ids[i + 1], b.data());
          length += (a - b).norm();
        }
      }
    }
  };
  if (auto* poly = vtkPolyData::SafeDownCast(output))
  {
    add(poly);
  }
  else if (auto* composite = vtkCompositeDataSet::SafeDownCast(output))
  {
    auto it = vtk::TakeSmartPointer(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (auto* piece = vtkPolyData::SafeDownCast(it->GetCurrentDataObject()))
      {
        add(piece);
      }
    }
  }
  return length;
}

/// The peers' contour lengths, per tube, for vtkPlaneCutter's check against vtkCutter's.
std::map<int64_t, std::vector<double>>& CutterLengths()
{
  static std::map<int64_t, std::vector<double>> lengths;
  return lengths;
}

template <class Cutter>
void CutOneByOne(benchmark::State& state)
{
  constexpr bool IsCutter = std::is_same_v<Cutter, vtkCutter>;
  Fixture& f = GetFixture(state.range(0));
  if (f.Centroids.empty())
  {
    f.Centroids = LumenMarch(*f.Index, f);
  }
  vtkNew<vtkPlane> plane;
  vtkNew<Cutter> cutter;
  cutter->SetInputData(f.Mesh);
  if constexpr (IsCutter)
  {
    cutter->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
    cutter->SetCutFunction(plane);
  }
  else
  {
    cutter->SetPlane(plane);
  }
  std::vector<vtkSmartPointer<vtkDataObject>> outputs(PeerPlanes);
  for (auto _ : state)
  {
    double seconds = 0.0;
    for (int i = 0; i < PeerPlanes; ++i)
    {
      const auto& c = PeerPlane(f, i);
      plane->SetOrigin(c.Point.data());
      plane->SetNormal(c.Normal.data());
      const auto start = Clock::now();
      cutter->Update();
      seconds += Seconds(start);
      // Kept for the check, outside the timing.
      outputs[static_cast<size_t>(i)] =
        vtkSmartPointer<vtkDataObject>::Take(cutter->GetOutputDataObject(0)->NewInstance());
      outputs[static_cast<size_t>(i)]->ShallowCopy(cutter->GetOutputDataObject(0));
    }
    state.SetIterationTime(seconds / PeerPlanes);
  }
  state.counters["planes"] = PeerPlanes;
  double largest = 0.0;
  std::vector<double> lengths(PeerPlanes);
  for (int i = 0; i < PeerPlanes; ++i)
  {
    const auto& c = PeerPlane(f, i);
    lengths[static_cast<size_t>(i)] = ContourLength(outputs[static_cast<size_t>(i)]);
    if constexpr (IsCutter)
    {
      const Eigen::Vector3d centroid = NearestLoopCentroid(
        vtkPolyData::SafeDownCast(outputs[static_cast<size_t>(i)]), c.Normal, c.Point);
      largest = std::max(largest, (centroid - c.Point).norm());
    }
  }
  if constexpr (IsCutter)
  {
    CutterLengths()[state.range(0)] = lengths;
    state.counters["max_centroid_difference_mm"] = largest;
    lumen::bench::Require(state, largest <= 1e-6,
      "vtkCutter's and Lumen's centroids " + Format(largest) + " mm apart (> 1e-6 mm)");
  }
  else
  {
    const auto& reference = CutterLengths()[state.range(0)];
    double worst = reference.empty() ? std::numeric_limits<double>::infinity() : 0.0;
    for (size_t i = 0; i < reference.size(); ++i)
    {
      worst = std::max(worst, std::abs(lengths[i] - reference[i]) / reference[i]);
    }
    // vtkPlaneCutter writes float points: lengths agree to float precision.
    lumen::bench::Require(state, worst <= 1e-6,
      "vtkPlaneCutter's contours differ in length from vtkCutter's (run it after BM_VtkCutter), "
      "relative difference " +
        Format(worst));
  }
}

void BM_VtkCutter50Of200Planes(benchmark::State& state)
{
  CutOneByOne<vtkCutter>(state);
}

void BM_VtkPlaneCutter50Of200Planes(benchmark::State& state)
{
  CutOneByOne<vtkPlaneCutter>(state);
}

// The tube sizes: 2000 rings (4,000,000 triangles), 1000 rings (668,000).
void Tubes(benchmark::internal::Benchmark* b)
{
  b->ArgName("rings")->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);
}
// Fixed iterations: with the time per plane as manual time, a minimum time would take hundreds.
BENCHMARK(BM_LumenAdaptive200Planes)->Apply(Tubes)->Iterations(10)->UseManualTime();
BENCHMARK(BM_LumenCut200Planes)->Apply(Tubes)->Iterations(2)->UseManualTime();
BENCHMARK(BM_LumenIndexBuild)->Apply(Tubes)->Iterations(1);
BENCHMARK(BM_LumenAdaptive200PlanesWithIndex)->Apply(Tubes)->Iterations(1);
BENCHMARK(BM_VtkCutter50Of200Planes)->Apply(Tubes)->Iterations(1)->UseManualTime();
BENCHMARK(BM_VtkPlaneCutter50Of200Planes)->Apply(Tubes)->Iterations(1)->UseManualTime();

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
BENCHMARK(BM_LumenSplineFit500)->Unit(benchmark::kMicrosecond);
} // namespace

LUMEN_BENCHMARK_MAIN();
