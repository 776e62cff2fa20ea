// vtkLumenBSplinePath and lumen::path::ComputePath on tubes with a known centreline: straight
// line, helix, a sharp bend the coarse fit cuts through (refinement must fix it), bad input.
#include "lumenError.h"
#include "lumenPath.h"
#include "lumenTubeMesh.h"
#include "vtkLumenBSplinePath.h"
#include "vtkLumenSliceCentroids.h"

#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cmath>

using lumen::test::MakeTube;

namespace
{
vtkSmartPointer<vtkPolyData> PolylineOf(const std::vector<Eigen::Vector3d>& points)
{
  vtkNew<vtkPoints> p;
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(static_cast<vtkIdType>(points.size()));
  for (const auto& x : points)
  {
    lines->InsertCellPoint(p->InsertNextPoint(x.data()));
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(p);
  data->SetLines(lines);
  return data;
}

struct ErrorCatcher
{
  explicit ErrorCatcher(vtkObject* object)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback(
      [](vtkObject*, unsigned long event, void* client, void* data)
      {
        auto* self = static_cast<ErrorCatcher*>(client);
        (event == vtkCommand::ErrorEvent ? self->Errors : self->Warnings) +=
          static_cast<const char*>(data);
      });
    object->AddObserver(vtkCommand::ErrorEvent, this->Command);
    object->AddObserver(vtkCommand::WarningEvent, this->Command);
  }
  std::string Errors;
  std::string Warnings;
  vtkNew<vtkCallbackCommand> Command;
};
} // namespace

TEST(BSplinePath, StraightCylinderGivesAStraightLine)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 120 }), 0, 1, 121, 48, 9);
  lumen::path::PathParameters parameters;
  parameters.Start = { 0.5, -0.3, 3 };
  parameters.End = { -0.2, 0.4, 117 };
  const auto result = lumen::path::ComputePath(tube, parameters);
  vtkPolyData* path = result.Path;
  ASSERT_GT(path->GetNumberOfPoints(), 100);
  double first[3];
  double last[3];
  path->GetPoint(0, first);
  path->GetPoint(path->GetNumberOfPoints() - 1, last);
  EXPECT_LT((Eigen::Vector3d(first) - Eigen::Vector3d(0.5, -0.3, 3)).norm(), 1e-9);
  EXPECT_LT((Eigen::Vector3d(last) - Eigen::Vector3d(-0.2, 0.4, 117)).norm(), 1e-9);
  double worst = 0.0;
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
  {
    double x[3];
    path->GetPoint(i, x);
    // Away from the off-axis end points the path runs along the axis.
    if (x[2] > 20 && x[2] < 100)
    {
      worst = std::max(worst, std::hypot(x[0], x[1]));
    }
  }
  EXPECT_LT(worst, 0.05);
  vtkDataArray* arc = path->GetPointData()->GetArray("ArcLength");
  ASSERT_NE(arc, nullptr);
  EXPECT_NEAR(arc->GetTuple1(1) - arc->GetTuple1(0), 1.0, 1e-9);
  ASSERT_NE(path->GetPointData()->GetArray("Clearance"), nullptr);
  EXPECT_GT(path->GetPointData()->GetArray("Clearance")->GetRange()[0], 0.3 * 9 - 1.0);
}

TEST(BSplinePath, HelixTubeGivesTheHelix)
{
  const double a = 25.0;
  const double b = 6.0;
  auto helix = lumen::test::Helix(a, b);
  auto tube = MakeTube(helix, 0.0, 4 * M_PI, 800, 40, 5.0);
  lumen::path::PathParameters parameters;
  parameters.Start = { helix(0.1).x(), helix(0.1).y(), helix(0.1).z() };
  parameters.End = { helix(4 * M_PI - 0.1).x(), helix(4 * M_PI - 0.1).y(),
    helix(4 * M_PI - 0.1).z() };
  parameters.PlaneSpacing = 1.5;
  const auto result = lumen::path::ComputePath(tube, parameters);
  vtkPolyData* path = result.Path;
  double worst = 0.0;
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
  {
    double x[3];
    path->GetPoint(i, x);
    const double t0 = std::atan2(x[1], x[0]);
    double best = 1e9;
    for (int turn = 0; turn <= 2; ++turn)
    {
      for (double dt = -0.3; dt <= 0.3; dt += 0.0005)
      {
        best = std::min(best, (Eigen::Vector3d(x) - helix(t0 + 2 * M_PI * turn + dt)).norm());
      }
    }
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 0.5) << result.Report;
  // The frames: unit, orthogonal.
  vtkDataArray* t = path->GetPointData()->GetArray("Tangent");
  vtkDataArray* n = path->GetPointData()->GetArray("Normal");
  ASSERT_NE(t, nullptr);
  ASSERT_NE(n, nullptr);
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); i += 17)
  {
    const Eigen::Vector3d ti(t->GetTuple3(i));
    const Eigen::Vector3d ni(n->GetTuple3(i));
    EXPECT_NEAR(ti.norm(), 1.0, 1e-9);
    EXPECT_NEAR(ni.dot(ti), 0.0, 1e-9);
  }
}

TEST(BSplinePath, RefinementFixesACutCornerAndReportsIt)
{
  // An L-shaped tube with a tight bend: 5 control points cut the corner through the wall.
  auto tube = MakeTube(lumen::test::LBend(), 0.0, 3.0, 700, 40, 5.0);
  lumen::path::PathParameters parameters;
  parameters.Start = { 0, 0, 85 };
  parameters.End = { 85, 0, 0 };
  parameters.NumberOfControlPoints = 5;
  const auto result = lumen::path::ComputePath(tube, parameters);
  EXPECT_NE(result.Report.find("refinement rounds"), std::string::npos);
  EXPECT_EQ(result.Report.find(" 0 refinement rounds"), std::string::npos) << result.Report;
  vtkDataArray* clearance = result.Path->GetPointData()->GetArray("Clearance");
  vtkDataArray* radius = result.Path->GetPointData()->GetArray("Radius");
  ASSERT_NE(clearance, nullptr);
  for (vtkIdType i = 0; i < result.Path->GetNumberOfPoints(); ++i)
  {
    EXPECT_GE(clearance->GetTuple1(i), 0.3 * radius->GetTuple1(i) - 1e-9) << i;
  }

  // Without refinement the same fit leaves the lumen: an error, not a silent success.
  parameters.MaximumRefinements = 0;
  try
  {
    lumen::path::ComputePath(tube, parameters);
    FAIL() << "a path through the wall was accepted";
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("leaves the lumen"), std::string::npos) << e.what();
  }
  // AllowOutside writes it with a warning and marks the samples.
  parameters.AllowOutside = true;
  const auto outside = lumen::path::ComputePath(tube, parameters);
  EXPECT_LT(outside.Path->GetNumberOfPoints(), result.Path->GetNumberOfPoints() + 50);
  vtkDataArray* near = outside.Path->GetPointData()->GetArray("Clearance");
  vtkDataArray* nearRadius = outside.Path->GetPointData()->GetArray("Radius");
  ASSERT_NE(near, nullptr);
  ASSERT_NE(outside.Path->GetPointData()->GetArray("Inside"), nullptr);
  bool tooClose = false;
  for (vtkIdType i = 0; i < outside.Path->GetNumberOfPoints(); ++i)
  {
    tooClose = tooClose || near->GetTuple1(i) < 0.3 * nearRadius->GetTuple1(i);
  }
  EXPECT_TRUE(tooClose);
  ASSERT_FALSE(outside.Warnings.empty());
  EXPECT_NE(outside.Warnings.back().find("leaves the lumen"), std::string::npos);
}

TEST(BSplinePath, TooFewCentroidsIsAnError)
{
  auto centroids = PolylineOf({ { 0, 0, 0 }, { 1, 0, 0 }, { 2, 1, 0 } });
  vtkNew<vtkLumenBSplinePath> filter;
  ErrorCatcher errors(filter);
  filter->SetInputData(centroids);
  filter->Update();
  EXPECT_NE(errors.Errors.find("at least 4 centroids"), std::string::npos) << errors.Errors;
  filter->SetDegree(2);
  filter->Update();
  EXPECT_TRUE(errors.Errors.find("at least 4") != std::string::npos);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints() > 0, true);
}

TEST(BSplinePath, StartOutsideTheLumenIsAnError)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 50 }), 0, 1, 51, 32, 5);
  lumen::path::PathParameters parameters;
  parameters.Start = { 0, 9, 10 };
  try
  {
    lumen::path::ComputePath(tube, parameters);
    FAIL();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("start point"), std::string::npos) << e.what();
  }
}

TEST(BSplinePath, EvaluateAgainstTheTrueCentreline)
{
  auto tube = MakeTube(lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 100 }), 0, 1, 101, 48, 8);
  lumen::path::PathParameters parameters;
  const auto result = lumen::path::ComputePath(tube, parameters);
  auto truth = PolylineOf({ { 0, 0, 0 }, { 0, 0, 50 }, { 0, 0, 100 } });
  auto wrong = PolylineOf({ { 30, 0, 0 }, { 30, 0, 100 } });
  vtkNew<vtkPolyData> both;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (auto* line : { wrong.Get(), truth.Get() })
  {
    lines->InsertNextCell(line->GetNumberOfPoints());
    for (vtkIdType i = 0; i < line->GetNumberOfPoints(); ++i)
    {
      lines->InsertCellPoint(points->InsertNextPoint(line->GetPoint(i)));
    }
  }
  both->SetPoints(points);
  both->SetLines(lines);
  const auto e = lumen::path::EvaluatePath(result.Path, both, tube);
  EXPECT_EQ(e.ReferenceLine, 1);
  EXPECT_LT(e.MeanDistance, 0.05);
  EXPECT_LT(e.MaxDistance, 0.1);
  EXPECT_GT(e.Coverage, 0.9);
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_GT(e.MinimumClearance, 0.0);
  const auto off = lumen::path::EvaluatePath(result.Path, wrong, tube);
  EXPECT_GT(off.MeanDistance, 29.0);
  EXPECT_EQ(off.Coverage, 0.0);
}

TEST(BSplinePath, ParametersRoundTripThroughJsonAndRejectUnknownKeys)
{
  lumen::path::PathParameters p;
  p.Planes = "axis";
  p.Start = { 1, 2, 3 };
  p.NumberOfControlPoints = 12;
  const auto q = lumen::path::PathParameters::FromJson(p.ToJson(), "path.json");
  EXPECT_EQ(q.ToJson(), p.ToJson());
  EXPECT_THROW(lumen::path::PathParameters::FromJson({ { "plnes", "axis" } }, "path.json"),
    lumen::ParameterError);
  p.Planes = "diagonal";
  EXPECT_THROW(p.Validate(), lumen::ParameterError);
}

TEST(BSplinePath, AnAbortDuringTheRefinementGivesAnEmptyOutputAndNoError)
{
  // The L-shaped tube of RefinementFixesACutCornerAndReportsIt, whose five-control fit is refined.
  auto tube = MakeTube(lumen::test::LBend(), 0.0, 3.0, 700, 40, 5.0);
  vtkNew<vtkLumenSliceCentroids> centroids;
  centroids->SetInputData(tube);
  centroids->SetPlaneSpacing(5.0);
  centroids->SetStartPoint(0, 0, 85);
  centroids->UseStartPointOn();
  centroids->SetEndPoint(85, 0, 0);
  centroids->UseEndPointOn();
  vtkNew<vtkLumenBSplinePath> filter;
  filter->SetInputConnection(centroids->GetOutputPort());
  filter->SetSurfaceData(tube);
  filter->SetNumberOfControlPoints(5);
  ErrorCatcher errors(filter);
  filter->Update();
  ASSERT_GT(filter->GetNumberOfRefinements(), 0) << filter->GetRefinementReport();
  const vtkIdType samples = filter->GetOutput()->GetNumberOfPoints();
  ASSERT_GT(samples, 100);

  // Aborted from a progress observer at its n-th event (the first is the pipeline's own 0):
  // before the fit, and in the first and second refinement rounds.
  struct Abort
  {
    int At = 0;
    int Events = 0;
  } abort;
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
  for (const int at : { 2, 4, 5 })
  {
    abort = { at, 0 };
    filter->Modified();
    filter->Update();
    EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0) << "abort at event " << at;
    EXPECT_LE(abort.Events, at + 1) << "abort at event " << at;
  }
  EXPECT_TRUE(errors.Errors.empty()) << errors.Errors;
  // The next update runs in full again.
  abort = { -1, 0 };
  filter->Modified();
  filter->Update();
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), samples);
}
