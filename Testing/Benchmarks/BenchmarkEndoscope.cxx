// The endoscope's collision query (distance to the wall and closest point), Lumen beside its VTK
// peers in one run, on the 4M-triangle helix tube (radius 10 mm around a helix of radius 40 mm
// and pitch 2 pi 30 mm; Modules/Path/Testing/lumenTubeMesh.h), each query one iteration:
// - BM_LumenWallLocator: lumen::rendering::WallLocator::FindClosestPoint;
// - BM_VtkImplicitPolyDataDistance: vtkImplicitPolyDataDistance::EvaluateFunction (the peer);
// - BM_VtkStaticCellLocator: vtkStaticCellLocator::FindClosestPoint;
// over 1000 fixed points inside the lumen (uniform over cross-sections of radius 8 mm, so up to
// 2 mm from the wall). The "OnAxis" variants query points on the tube's axis, the worst case of
// an exact search: the whole ring of wall around the point is equally far.
// - BM_LumenCollisionQuery(OnAxis): lumen::rendering::WallCollision::Query, the query the
//   endoscope makes at every sub-step: exact where the wall is within the clearance (2 mm),
//   within 1 % of the distance beyond it;
// - BM_LumenMove: one 1 mm step of lumen::rendering::WallCollision::Move from the same points
//   (in random directions, so some meet the wall).
// Run: BenchmarkEndoscope --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "lumenCollision.h"
#include "lumenTubeMesh.h"
#include "lumenWallLocator.h"

#include <benchmark/benchmark.h>

#include <vtkGenericCell.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkPolyData.h>
#include <vtkStaticCellLocator.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace
{

constexpr double Pi = 3.14159265358979323846;

struct Fixture
{
  vtkSmartPointer<vtkPolyData> Mesh;
  std::vector<Eigen::Vector3d> Inside;
  std::vector<Eigen::Vector3d> OnAxis;
  std::vector<Eigen::Vector3d> Steps; ///< 1 mm, random directions
  std::unique_ptr<lumen::rendering::WallCollision> Collision;
  double LumenBuildSeconds = 0.0;
  vtkSmartPointer<vtkImplicitPolyDataDistance> Distance;
  double DistanceBuildSeconds = 0.0;
  vtkSmartPointer<vtkStaticCellLocator> Locator;
  double LocatorBuildSeconds = 0.0;
};

double SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Fixture& Data()
{
  static Fixture fixture = []
  {
    Fixture f;
    const auto helix = lumen::test::Helix(40, 30);
    f.Mesh = lumen::test::MakeTube(helix, 0, 2 * Pi, 2000, 1000, 10.0);
    std::mt19937 random(2024);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 1000; ++i)
    {
      const double t = 0.2 + (2 * Pi - 0.4) * u(random);
      const Eigen::Vector3d c = helix(t);
      const Eigen::Vector3d tangent = (helix(t + 1e-6) - helix(t - 1e-6)).normalized();
      const Eigen::Vector3d a = tangent.unitOrthogonal();
      const Eigen::Vector3d b = tangent.cross(a);
      const double angle = 2 * Pi * u(random);
      const double r = 8.0 * std::sqrt(u(random));
      f.Inside.push_back(c + r * (std::cos(angle) * a + std::sin(angle) * b));
      f.OnAxis.push_back(c);
      Eigen::Vector3d step(u(random) - 0.5, u(random) - 0.5, u(random) - 0.5);
      f.Steps.push_back(step.normalized());
    }
    auto start = std::chrono::steady_clock::now();
    f.Collision = std::make_unique<lumen::rendering::WallCollision>(f.Mesh);
    f.LumenBuildSeconds = SecondsSince(start);
    start = std::chrono::steady_clock::now();
    f.Distance = vtkSmartPointer<vtkImplicitPolyDataDistance>::New();
    f.Distance->SetInput(f.Mesh);
    f.DistanceBuildSeconds = SecondsSince(start);
    start = std::chrono::steady_clock::now();
    f.Locator = vtkSmartPointer<vtkStaticCellLocator>::New();
    f.Locator->SetDataSet(f.Mesh);
    f.Locator->BuildLocator();
    f.LocatorBuildSeconds = SecondsSince(start);
    return f;
  }();
  return fixture;
}

template <class Query>
void Run(benchmark::State& state, const std::vector<Eigen::Vector3d>& points, double buildSeconds,
  Query query)
{
  size_t i = 0;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(query(points[i]));
    i = (i + 1) % points.size();
  }
  state.counters["build_s"] = buildSeconds;
  state.counters["triangles"] = static_cast<double>(Data().Mesh->GetNumberOfCells());
}

double Lumen(const Eigen::Vector3d& x)
{
  return Data().Collision->GetLocator().FindClosestPoint(x).Distance;
}

double Collision(const Eigen::Vector3d& x)
{
  return Data().Collision->Query(x).Distance;
}

double Implicit(const Eigen::Vector3d& x)
{
  return Data().Distance->EvaluateFunction(const_cast<double*>(x.data()));
}

double Static(const Eigen::Vector3d& x)
{
  thread_local vtkNew<vtkGenericCell> cell;
  double closest[3];
  vtkIdType cellId = -1;
  int subId = 0;
  double distance2 = 0.0;
  Data().Locator->FindClosestPoint(x.data(), closest, cell, cellId, subId, distance2);
  return distance2;
}

void BM_LumenWallLocator(benchmark::State& state)
{
  Run(state, Data().Inside, Data().LumenBuildSeconds, Lumen);
}

void BM_VtkImplicitPolyDataDistance(benchmark::State& state)
{
  Run(state, Data().Inside, Data().DistanceBuildSeconds, Implicit);
}

void BM_VtkStaticCellLocator(benchmark::State& state)
{
  Run(state, Data().Inside, Data().LocatorBuildSeconds, Static);
}

void BM_LumenWallLocatorOnAxis(benchmark::State& state)
{
  Run(state, Data().OnAxis, Data().LumenBuildSeconds, Lumen);
}

void BM_LumenCollisionQuery(benchmark::State& state)
{
  Run(state, Data().Inside, Data().LumenBuildSeconds, Collision);
}

void BM_LumenCollisionQueryOnAxis(benchmark::State& state)
{
  Run(state, Data().OnAxis, Data().LumenBuildSeconds, Collision);
}

void BM_VtkImplicitPolyDataDistanceOnAxis(benchmark::State& state)
{
  Run(state, Data().OnAxis, Data().DistanceBuildSeconds, Implicit);
}

void BM_LumenMove(benchmark::State& state)
{
  const Fixture& f = Data();
  size_t i = 0;
  int collisions = 0;
  for (auto _ : state)
  {
    const auto result = f.Collision->Move(f.Inside[i], f.Inside[i] + f.Steps[i]);
    collisions += result.Collided ? 1 : 0;
    benchmark::DoNotOptimize(result.Position);
    i = (i + 1) % f.Inside.size();
  }
  state.counters["collided"] = benchmark::Counter(collisions, benchmark::Counter::kAvgIterations);
}

} // namespace

BENCHMARK(BM_LumenWallLocator)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VtkImplicitPolyDataDistance)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VtkStaticCellLocator)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LumenWallLocatorOnAxis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VtkImplicitPolyDataDistanceOnAxis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LumenCollisionQuery)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LumenCollisionQueryOnAxis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LumenMove)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
