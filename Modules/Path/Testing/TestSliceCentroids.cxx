// vtkLumenSliceCentroids and the plane-cutting core on tubes whose centreline is known.
#include "lumenCentroids.h"
#include "lumenPathMesh.h"
#include "lumenSlicing.h"
#include "lumenTubeMesh.h"
#include "vtkLumenSliceCentroids.h"

#include <gtest/gtest.h>

#include <vtkAppendPolyData.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

using lumen::test::MakeTube;

namespace
{
/// The mesh's points and triangles as the slicing index takes them.
std::pair<std::vector<double>, std::vector<std::array<int, 3>>> Triangles(vtkPolyData* mesh)
{
  std::pair<std::vector<double>, std::vector<std::array<int, 3>>> out;
  size_t degenerate = 0;
  size_t other = 0;
  lumen::path::ExtractTriangles(mesh, out.first, out.second, degenerate, other);
  return out;
}

/// Both meshes in one polydata (two components).
vtkSmartPointer<vtkPolyData> Appended(vtkPolyData* a, vtkPolyData* b)
{
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(a);
  append->AddInputData(b);
  append->Update();
  return append->GetOutput();
}
/// Counts VTK errors and warnings of one object (and keeps them off the console).
struct Messages
{
  explicit Messages(vtkObject* object)
    : Object(object)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject*, unsigned long event, void* client, void* data)
      {
        auto* self = static_cast<Messages*>(client);
        (event == vtkCommand::ErrorEvent ? self->Errors : self->Warnings) +=
          std::string(static_cast<const char*>(data)) + "\n";
      });
    object->AddObserver(vtkCommand::ErrorEvent, this->Command);
    object->AddObserver(vtkCommand::WarningEvent, this->Command);
  }
  /// The object may outlive these messages: it must not call back into them.
  ~Messages() { this->Object->RemoveObserver(this->Command); }
  Messages(const Messages&) = delete;
  Messages& operator=(const Messages&) = delete;
  vtkObject* Object;
  std::string Errors;
  std::string Warnings;
  vtkNew<vtkCallbackCommand> Command;
};

double DistanceToHelixAxis(const Eigen::Vector3d& p, double a, double b)
{
  // Distance from p to the helix (a cos t, a sin t, b t) by a fine search around p's angle.
  double best = 1e9;
  const double t0 = std::atan2(p.y(), p.x());
  for (int turn = -3; turn <= 3; ++turn)
  {
    for (double dt = -0.5; dt <= 0.5; dt += 0.0005)
    {
      const double t = t0 + 2 * M_PI * turn + dt;
      best = std::min(best, (p - Eigen::Vector3d(a * std::cos(t), a * std::sin(t), b * t)).norm());
    }
  }
  return best;
}
} // namespace

TEST(Slicing, LoopPropertiesOfASquare)
{
  std::vector<Eigen::Vector3d> square = { { 0, 0, 5 }, { 2, 0, 5 }, { 2, 2, 5 }, { 0, 2, 5 } };
  Eigen::Vector3d c;
  double area = 0;
  double perimeter = 0;
  lumen::path::LoopProperties(square, Eigen::Vector3d::UnitZ(), c, area, perimeter);
  EXPECT_NEAR(area, 4.0, 1e-12);
  EXPECT_NEAR(perimeter, 8.0, 1e-12);
  EXPECT_LT((c - Eigen::Vector3d(1, 1, 5)).norm(), 1e-12);
  EXPECT_TRUE(lumen::path::LoopContains(square, Eigen::Vector3d::UnitZ(), { 1.9, 0.1, 5 }));
  EXPECT_FALSE(lumen::path::LoopContains(square, Eigen::Vector3d::UnitZ(), { 2.1, 1, 5 }));
}

TEST(Slicing, CutOfACylinderIsOneClosedCircle)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 100 }), 0, 1, 101, 64, 10);
  const auto [points, triangles] = Triangles(tube);
  const lumen::path::MeshSliceIndex index(points, triangles);
  for (double z : { 0.5, 33.3, 50.0, 99.5 }) // 50.0 passes exactly through a ring of vertices
  {
    const auto cut = index.Cut({ 0, 0, z }, Eigen::Vector3d::UnitZ());
    ASSERT_EQ(cut.Loops.size(), 1u) << z;
    EXPECT_TRUE(cut.Loops[0].Closed) << z;
    const double polygonArea = 0.5 * 64 * 100 * std::sin(2 * M_PI / 64);
    EXPECT_NEAR(cut.Loops[0].Area, polygonArea, 1e-6) << z;
    EXPECT_LT((cut.Loops[0].Centroid - Eigen::Vector3d(0, 0, z)).norm(), 1e-9) << z;
  }
  // A small ball around the axis cuts only part of the circle: the loop comes back open.
  const auto partial = index.Cut({ 0, 0, 40 }, Eigen::Vector3d::UnitZ(), { 10, 0, 40 }, 3.0);
  ASSERT_FALSE(partial.Loops.empty());
  EXPECT_FALSE(partial.Loops[0].Closed);
  // A plane beyond the mesh misses it.
  EXPECT_TRUE(index.Cut({ 0, 0, 150 }, Eigen::Vector3d::UnitZ()).Loops.empty());
  EXPECT_TRUE(lumen::path::IsInsideMesh(index, { 1, 2, 30 }));
  EXPECT_FALSE(lumen::path::IsInsideMesh(index, { 11, 0, 30 }));
}

TEST(Slicing, TraceFollowsTheContourTheCutFinds)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 100 }), 0, 1, 101, 64, 10);
  const auto [points, triangles] = Triangles(tube);
  lumen::path::MeshSliceIndex index(points, triangles);
  index.BuildAdjacency();
  ASSERT_TRUE(index.HasAdjacency());
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const auto first = index.Cut({ 0, 0, 20.5 }, z);
  ASSERT_EQ(first.Loops.size(), 1u);
  ASSERT_EQ(first.Loops[0].Triangles.size(), 128u);
  // From the loop at 20.5 to planes 7 rings on (one through a ring of vertices) and tilted.
  for (const Eigen::Vector3d& normal : { z, Eigen::Vector3d(0.3, 0.1, 1.0).normalized() })
  {
    for (double h : { 27.5, 50.0 })
    {
      const Eigen::Vector3d origin(0, 0, h);
      const auto cut = index.Cut(origin, normal);
      ASSERT_EQ(cut.Loops.size(), 1u);
      lumen::path::ContourLoop traced;
      ASSERT_TRUE(index.Trace(origin, normal, first.Loops[0].Triangles, traced)) << h;
      EXPECT_TRUE(traced.Closed);
      EXPECT_EQ(traced.Points.size(), cut.Loops[0].Points.size()) << h;
      EXPECT_NEAR(traced.Area, cut.Loops[0].Area, 1e-9) << h;
      EXPECT_NEAR(traced.Perimeter, cut.Loops[0].Perimeter, 1e-9) << h;
      EXPECT_LT((traced.Centroid - cut.Loops[0].Centroid).norm(), 1e-9) << h;
      EXPECT_LT((traced.WallTensor - cut.Loops[0].WallTensor).norm(), 1e-9) << h;
      auto a = traced.Triangles;
      auto b = cut.Loops[0].Triangles;
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      EXPECT_EQ(a, b) << h;
    }
  }
  // No seeds, or a plane beyond the mesh: nothing to trace.
  lumen::path::ContourLoop none;
  EXPECT_FALSE(index.Trace({ 0, 0, 30 }, z, {}, none));
  EXPECT_FALSE(index.Trace({ 0, 0, 150 }, z, first.Loops[0].Triangles, none));

  // Without its end caps the tube is open: a plane through the open end has no closed contour
  // there, and the trace says so (the cut is the fallback).
  vtkNew<vtkCellArray> walls;
  for (vtkIdType c = 0; c + 2 * 64 < tube->GetNumberOfCells(); ++c)
  {
    walls->InsertNextCell(tube->GetCell(c));
  }
  vtkNew<vtkPolyData> open;
  open->SetPoints(tube->GetPoints());
  open->SetPolys(walls);
  const auto [openPoints, openTriangles] = Triangles(open);
  lumen::path::MeshSliceIndex openIndex(openPoints, openTriangles, false);
  openIndex.BuildAdjacency();
  const auto openFirst = openIndex.Cut({ 0, 0, 95.5 }, z);
  ASSERT_EQ(openFirst.Loops.size(), 1u);
  ASSERT_TRUE(openFirst.Loops[0].Closed);
  EXPECT_FALSE(openIndex.Trace(
    { 0, 0, 99.0 }, Eigen::Vector3d(1, 0, 1).normalized(), openFirst.Loops[0].Triangles, none));
}

TEST(SliceCentroids, TracedAndCutMarchesGiveTheSameCentroids)
{
  const double a = 30.0;
  const double b = 8.0;
  auto tube = MakeTube(lumen::test::Helix(a, b), 0.0, 3 * M_PI, 600, 48, 6.0);
  const auto [points, triangles] = Triangles(tube);
  const lumen::path::MeshSliceIndex cutIndex(points, triangles);
  lumen::path::MeshSliceIndex tracedIndex(points, triangles);
  tracedIndex.BuildAdjacency();
  // Without the hierarchy: the planes the trace cannot follow scan every triangle.
  lumen::path::MeshSliceIndex scanIndex(points, triangles, false);
  scanIndex.BuildAdjacency();
  lumen::path::CentroidOptions options;
  options.Spacing = 1.5;
  options.End = lumen::test::Helix(a, b)(3 * M_PI - 0.3);
  const Eigen::Vector3d start = lumen::test::Helix(a, b)(0.3);
  Eigen::Vector3d direction;
  ASSERT_TRUE(lumen::path::InitialDirection(cutIndex, start, options.End, direction));
  lumen::path::CentroidReport cutReport;
  const auto cut =
    lumen::path::AdaptiveCentroids(cutIndex, start, direction, true, options, cutReport);
  EXPECT_EQ(cutReport.TracedPlanes, 0);
  for (const lumen::path::MeshSliceIndex* index : { &tracedIndex, &scanIndex })
  {
    lumen::path::CentroidReport report;
    const auto traced =
      lumen::path::AdaptiveCentroids(*index, start, direction, true, options, report);
    EXPECT_TRUE(report.ReachedEnd);
    EXPECT_GT(report.TracedPlanes, 0.9 * report.Planes);
    ASSERT_EQ(traced.size(), cut.size());
    for (size_t i = 0; i < cut.size(); ++i)
    {
      EXPECT_LT((traced[i].Point - cut[i].Point).norm(), 1e-9) << i;
      EXPECT_LT((traced[i].Normal - cut[i].Normal).norm(), 1e-9) << i;
      EXPECT_NEAR(traced[i].Area, cut[i].Area, 1e-9) << i;
    }
  }
}

TEST(SliceCentroids, AdaptiveCentroidsOfAHelixTubeLieOnTheHelix)
{
  const double a = 30.0;
  const double b = 8.0;
  auto tube = MakeTube(lumen::test::Helix(a, b), 0.0, 3 * M_PI, 600, 48, 6.0);
  vtkNew<vtkLumenSliceCentroids> filter;
  Messages messages(filter);
  filter->SetInputData(tube);
  // Seeds one and a half radii inside the ends: closer, the smallest cross-section through the
  // seed is one that the end cap cuts short.
  const Eigen::Vector3d start = lumen::test::Helix(a, b)(0.3);
  filter->SetStartPoint(start.data());
  filter->UseStartPointOn();
  const Eigen::Vector3d end = lumen::test::Helix(a, b)(3 * M_PI - 0.3);
  filter->SetEndPoint(end.data());
  filter->UseEndPointOn();
  filter->SetPlaneSpacing(1.5);
  filter->Update();
  EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
  vtkPolyData* out = filter->GetOutput();
  const double length = 3 * M_PI * std::sqrt(a * a + b * b);
  EXPECT_GT(out->GetNumberOfPoints(), static_cast<vtkIdType>(0.9 * length / 1.5));
  double worst = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    worst = std::max(worst, DistanceToHelixAxis(Eigen::Vector3d(x), a, b));
  }
  // Polygon centroids of planes perpendicular to a curved tube: within a few % of the radius.
  EXPECT_LT(worst, 0.6);
  vtkDataArray* radius = out->GetPointData()->GetArray("EquivalentRadius");
  ASSERT_NE(radius, nullptr);
  EXPECT_NEAR(radius->GetTuple1(out->GetNumberOfPoints() / 2), 6.0, 0.3);
  double last[3];
  out->GetPoint(out->GetNumberOfPoints() - 1, last);
  EXPECT_LT((Eigen::Vector3d(last) - end).norm(), 1e-12);
}

TEST(SliceCentroids, AutomaticEndsFindBothEndsOfATube)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 120, 0, 0 }), 0, 1, 121, 32, 8);
  vtkNew<vtkLumenSliceCentroids> filter;
  Messages messages(filter);
  filter->SetInputData(tube);
  filter->Update();
  EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
  vtkPolyData* out = filter->GetOutput();
  ASSERT_GT(out->GetNumberOfPoints(), 40);
  double first[3];
  double last[3];
  out->GetPoint(0, first);
  out->GetPoint(out->GetNumberOfPoints() - 1, last);
  EXPECT_LT(std::min(first[0], last[0]), 4.0);
  EXPECT_GT(std::max(first[0], last[0]), 116.0);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    EXPECT_LT(std::hypot(x[1], x[2]), 1e-6) << i;
  }
}

TEST(SliceCentroids, AxisModeAveragesBothLimbsOfAUTube)
{
  // A U-shaped tube: planes along its principal axis cut both limbs, and the report's average
  // of all cut points falls between them, outside the lumen - what the adaptive mode fixes.
  const auto u = [](double t)
  {
    if (t < 1.0)
    {
      return Eigen::Vector3d(-20, 0, 100 * (1 - t));
    }
    if (t < 2.0)
    {
      const double a = M_PI * (t - 1.0);
      return Eigen::Vector3d(-20 * std::cos(a), 0, -20 * std::sin(a));
    }
    return Eigen::Vector3d(20, 0, 100 * (t - 2.0));
  };
  auto tube = MakeTube(u, 0.0, 3.0, 900, 40, 6.0);
  vtkNew<vtkLumenSliceCentroids> axis;
  axis->SetInputData(tube);
  axis->SetModeToAxis();
  axis->SetPlaneSpacing(5.0);
  axis->Update();
  vtkPolyData* out = axis->GetOutput();
  ASSERT_GT(out->GetNumberOfPoints(), 10);
  double mid[3];
  out->GetPoint(out->GetNumberOfPoints() / 2, mid);
  EXPECT_LT(std::abs(mid[0]), 1.0); // between the limbs at x = -20 and x = +20

  vtkNew<vtkLumenSliceCentroids> adaptive;
  Messages messages(adaptive);
  adaptive->SetInputData(tube);
  adaptive->SetStartPoint(-20, 0, 95);
  adaptive->UseStartPointOn();
  adaptive->SetEndPoint(20, 0, 95);
  adaptive->UseEndPointOn();
  adaptive->Update();
  EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
  out = adaptive->GetOutput();
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    // On the centreline: |x| = 20 on the limbs, radius 20 around the bend's centre below z=0.
    const double d =
      x[2] > 0 ? std::abs(std::abs(x[0]) - 20) : std::abs(std::hypot(x[0], x[2]) - 20);
    EXPECT_LT(d, 0.5) << i << ": " << x[0] << " " << x[2];
  }
}

TEST(SliceCentroids, StartOutsideTheLumenIsAnError)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 50 }), 0, 1, 51, 32, 5);
  vtkNew<vtkLumenSliceCentroids> filter;
  Messages messages(filter);
  filter->SetInputData(tube);
  filter->SetStartPoint(20, 0, 25);
  filter->UseStartPointOn();
  filter->Update();
  EXPECT_NE(messages.Errors.find("start point"), std::string::npos) << messages.Errors;
  EXPECT_NE(messages.Errors.find("outside"), std::string::npos) << messages.Errors;
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(SliceCentroids, EmptyInputGivesEmptyOutputAndNoTrianglesIsAnError)
{
  vtkNew<vtkPolyData> empty;
  vtkNew<vtkLumenSliceCentroids> filter;
  Messages messages(filter);
  filter->SetInputData(empty);
  filter->Update();
  EXPECT_TRUE(messages.Errors.empty());
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0);

  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0, 0, 0);
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  filter->SetInputData(cloud);
  filter->Update();
  EXPECT_NE(messages.Errors.find("no triangles"), std::string::npos) << messages.Errors;
}

TEST(SliceCentroids, DegenerateTrianglesAndSeveralComponentsAreWarnings)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 60, 0, 0 }), 0, 1, 61, 24, 5);
  auto other = MakeTube(lumen::test::StraightLine({ 0, 40, 0 }, { 20, 40, 0 }), 0, 1, 21, 24, 3);
  // The second tube, and a degenerate triangle by hand.
  tube = Appended(tube, other);
  const vtkIdType bad[3] = { 0, 0, 1 };
  tube->GetPolys()->InsertNextCell(3, bad);
  tube->Modified();
  vtkNew<vtkLumenSliceCentroids> filter;
  Messages messages(filter);
  filter->SetInputData(tube);
  filter->Update();
  EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
  EXPECT_NE(messages.Warnings.find("degenerate"), std::string::npos) << messages.Warnings;
  EXPECT_NE(messages.Warnings.find("components"), std::string::npos) << messages.Warnings;
}

TEST(SliceCentroids, OpenAndNonManifoldMeshesAreWarnings)
{
  const int sides = 24;
  auto closed = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 60, 0, 0 }), 0, 1, 61, sides, 5);
  // The same tube without its end caps (the last 2 * sides triangles).
  vtkNew<vtkCellArray> walls;
  for (vtkIdType c = 0; c + 2 * sides < closed->GetNumberOfCells(); ++c)
  {
    walls->InsertNextCell(closed->GetCell(c));
  }
  vtkNew<vtkPolyData> open;
  open->SetPoints(closed->GetPoints());
  open->SetPolys(walls);
  vtkNew<vtkLumenSliceCentroids> filter;
  {
    Messages messages(filter);
    filter->SetInputData(open);
    filter->SetStartPoint(10, 0.5, 0);
    filter->SetEndPoint(50, 0, -0.5);
    filter->UseStartPointOn();
    filter->UseEndPointOn();
    filter->Update();
    EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
    EXPECT_NE(
      messages.Warnings.find("open: " + std::to_string(2 * sides) + " edges"), std::string::npos)
      << messages.Warnings;
    EXPECT_EQ(messages.Warnings.find("manifold"), std::string::npos) << messages.Warnings;
    EXPECT_GT(filter->GetOutput()->GetNumberOfPoints(), 10);
  }

  // A fin: a third triangle on one of the closed tube's edges.
  const vtkIdType tip = closed->GetPoints()->InsertNextPoint(0.5, 0, 20);
  const vtkIdType fin[3] = { 0, 1, tip };
  closed->GetPolys()->InsertNextCell(3, fin);
  closed->Modified();
  Messages messages(filter);
  filter->SetInputData(closed);
  filter->Update();
  EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
  EXPECT_NE(messages.Warnings.find("not manifold: 1 edges"), std::string::npos)
    << messages.Warnings;
  // The fin's two free edges.
  EXPECT_NE(messages.Warnings.find("open: 2 edges"), std::string::npos) << messages.Warnings;
}

TEST(SliceCentroids, AxisPlanesThatMissTheMeshAreAWarning)
{
  // Two tubes end to end along x with a gap: the axis planes in the gap cut nothing.
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 20, 0, 0 }), 0, 1, 21, 24, 5);
  auto other = MakeTube(lumen::test::StraightLine({ 40, 0, 0 }, { 60, 0, 0 }), 0, 1, 21, 24, 5);
  tube = Appended(tube, other);
  tube->Modified();
  vtkNew<vtkLumenSliceCentroids> filter;
  Messages messages(filter);
  filter->SetInputData(tube);
  filter->SetModeToAxis();
  filter->SetNumberOfPlanes(30);
  filter->Update();
  EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
  // Planes at x = 1, 3, ..., 59: the ten strictly inside the gap (21 ... 39) miss.
  EXPECT_NE(messages.Warnings.find("10 of 30 axis planes missed the mesh"), std::string::npos)
    << messages.Warnings;
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 20);
}

TEST(SliceCentroids, EndOutsideTheLumenIsAnError)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 50 }), 0, 1, 51, 32, 5);
  vtkNew<vtkLumenSliceCentroids> filter;
  Messages messages(filter);
  filter->SetInputData(tube);
  filter->SetStartPoint(0, 0, 5);
  filter->SetEndPoint(0, 0, 60);
  filter->UseStartPointOn();
  filter->UseEndPointOn();
  filter->Update();
  EXPECT_NE(messages.Errors.find("end point"), std::string::npos) << messages.Errors;
  EXPECT_NE(messages.Errors.find("outside"), std::string::npos) << messages.Errors;
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0);
}

TEST(SliceCentroids, PrintSelfNamesEveryParameter)
{
  vtkNew<vtkLumenSliceCentroids> filter;
  std::ostringstream s;
  filter->Print(s);
  for (const char* name : { "Mode", "PlaneSpacing", "NumberOfPlanes", "MaximumNumberOfPlanes",
         "StartPoint", "UseStartPoint", "EndPoint", "UseEndPoint" })
  {
    EXPECT_NE(s.str().find(name), std::string::npos) << name;
  }
  filter->SetPlaneSpacing(-1.0);
  EXPECT_EQ(filter->GetPlaneSpacing(), 0.01); // clamped
}

TEST(SliceCentroids, AnAbortGivesAnEmptyOutputAndNoError)
{
  // A helix tube, marched from its automatic start and cut by axis planes, aborted from a
  // progress observer at its n-th event: in the mesh's copy, the index and the march.
  auto tube = MakeTube(lumen::test::Helix(25.0, 6.0), 0.0, 4 * M_PI, 800, 40, 5.0);
  struct Abort
  {
    int At = 0;
    int Events = 0;
  };
  for (const int mode : { vtkLumenSliceCentroids::ADAPTIVE, vtkLumenSliceCentroids::AXIS })
  {
    vtkNew<vtkLumenSliceCentroids> filter;
    filter->SetInputData(tube);
    filter->SetMode(mode);
    filter->SetPlaneSpacing(1.5);
    Messages messages(filter);
    Abort abort{ -1, 0 };
    vtkNew<vtkCallbackCommand> command;
    command->SetClientData(&abort);
    command->SetCallback(
      [](vtkObject* caller, unsigned long, void* client, void*)
      {
        auto* a = static_cast<Abort*>(client);
        if (++a->Events == a->At)
        {
          static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
        }
      });
    filter->AddObserver(vtkCommand::ProgressEvent, command);
    filter->Update();
    const vtkIdType centroids = filter->GetOutput()->GetNumberOfPoints();
    const int events = abort.Events;
    ASSERT_GT(centroids, 50) << mode;
    // Once per plane at least, so a march reports as often as it cuts.
    EXPECT_GE(events, filter->GetNumberOfPlanesCut() / 2) << mode;
    for (const int at : { 2, 5, events / 2, events - 3 })
    {
      abort = { at, 0 };
      filter->Modified();
      filter->Update();
      EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0) << mode << ", event " << at;
      EXPECT_LE(abort.Events, at + 1) << mode << ", event " << at;
    }
    EXPECT_TRUE(messages.Errors.empty()) << messages.Errors;
    abort = { -1, 0 };
    filter->Modified();
    filter->Update();
    EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), centroids) << mode;
  }
}
