// Branch-aware paths on a synthetic Y: a stem of radius 5 mm from (0,0,-40) to the fork at the
// origin, a long branch A of radius 3.5 mm to (25,0,30) and a short branch B to (-20,0,20). The
// surface is the zero level of the distance to the three segments, from VTK's flying edges.
#include "lumenClearance.h"
#include "lumenError.h"
#include "lumenPath.h"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace
{
using Eigen::Vector3d;

const Vector3d Fork(0.0, 0.0, 0.0);
const Vector3d StemEnd(0.0, 0.0, -40.0);
const Vector3d TipA(25.0, 0.0, 30.0);
const Vector3d TipB(-20.0, 0.0, 20.0);

double SegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b)
{
  const Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

/// Positive inside the Y.
double Inside(const Vector3d& p)
{
  return std::max({ 5.0 - SegmentDistance(p, StemEnd, Fork), 3.5 - SegmentDistance(p, Fork, TipA),
    3.5 - SegmentDistance(p, Fork, TipB) });
}

vtkSmartPointer<vtkPolyData> MakeY()
{
  vtkNew<vtkImageData> image;
  const double h = 0.5;
  image->SetOrigin(-30.0, -8.0, -48.0);
  image->SetSpacing(h, h, h);
  image->SetDimensions(121, 33, 165);
  image->AllocateScalars(VTK_FLOAT, 1);
  for (int k = 0; k < 165; ++k)
  {
    for (int j = 0; j < 33; ++j)
    {
      for (int i = 0; i < 121; ++i)
      {
        const Vector3d p(-30.0 + h * i, -8.0 + h * j, -48.0 + h * k);
        *static_cast<float*>(image->GetScalarPointer(i, j, k)) = static_cast<float>(Inside(p));
      }
    }
  }
  vtkNew<vtkFlyingEdges3D> surface;
  surface->SetInputData(image);
  surface->SetValue(0, 0.0);
  surface->ComputeNormalsOff();
  surface->Update();
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(surface->GetOutput());
  return mesh;
}

std::vector<Vector3d> Points(vtkPolyData* line)
{
  std::vector<Vector3d> points;
  for (vtkIdType i = 0; i < line->GetNumberOfPoints(); ++i)
  {
    double x[3];
    line->GetPoint(i, x);
    points.emplace_back(x[0], x[1], x[2]);
  }
  return points;
}

/// Every sample inside, by the clearance the refinement enforces.
void ExpectInside(vtkPolyData* surface, const std::vector<Vector3d>& samples)
{
  lumen::path::LumenClearance clearance(surface);
  for (const auto& p : samples)
  {
    ASSERT_LT(clearance.SignedDistance(p), 0.0) << p.transpose();
  }
}

class BranchPath : public ::testing::Test
{
protected:
  static void SetUpTestSuite() { Surface = MakeY(); }
  static void TearDownTestSuite() { Surface = nullptr; }
  static vtkSmartPointer<vtkPolyData> Surface;
};
vtkSmartPointer<vtkPolyData> BranchPath::Surface;
} // namespace

TEST_F(BranchPath, DefaultGoesFromTheWidestEndToTheFarthestTip)
{
  lumen::path::PathParameters parameters;
  const auto result = lumen::path::ComputePath(Surface, parameters);
  EXPECT_EQ(result.Method, "route");
  EXPECT_EQ(result.BranchTips, 2);
  const auto samples = Points(result.Path);
  ASSERT_GT(samples.size(), 50u);
  ExpectInside(Surface, samples);
  EXPECT_LT((samples.front() - StemEnd).norm(), 5.0);
  EXPECT_LT((samples.back() - TipA).norm(), 4.0);
  // Along the stem and branch A, not between A and B at the fork.
  double sum = 0.0;
  double worst = 0.0;
  for (const auto& p : samples)
  {
    const double d = std::min(SegmentDistance(p, StemEnd, Fork), SegmentDistance(p, Fork, TipA));
    sum += d;
    worst = std::max(worst, d);
  }
  EXPECT_LT(sum / samples.size(), 0.8);
  EXPECT_LT(worst, 2.5);
}

TEST_F(BranchPath, EndPicksTheBranch)
{
  lumen::path::PathParameters parameters;
  parameters.End = std::array<double, 3>{ -17.0, 0.0, 17.0 };
  const auto result = lumen::path::ComputePath(Surface, parameters);
  const auto samples = Points(result.Path);
  ExpectInside(Surface, samples);
  EXPECT_LT((samples.back() - Vector3d(-17.0, 0.0, 17.0)).norm(), 1e-6);
  for (const auto& p : samples)
  {
    EXPECT_LT(std::min(SegmentDistance(p, StemEnd, Fork), SegmentDistance(p, Fork, TipB)), 2.5);
  }
}

TEST_F(BranchPath, TargetRoutesToTheBranchWhoseWallIsNearest)
{
  // 8 mm from branch B's axis at its middle, on the side away from A: B's wall is 4.5 mm away,
  // the stem's more than 10 mm.
  const Vector3d middleB = 0.5 * (Fork + TipB);
  const Vector3d target = middleB + 8.0 * Vector3d(-1.0, 0.0, -1.0).normalized();
  lumen::path::PathParameters parameters;
  parameters.Target = std::array<double, 3>{ target.x(), target.y(), target.z() };
  const auto result = lumen::path::ComputePath(Surface, parameters);
  const auto samples = Points(result.Path);
  ExpectInside(Surface, samples);
  EXPECT_NEAR(result.TargetWallDistance, 4.5, 1.0);
  EXPECT_NEAR(result.TargetEndDistance, (samples.back() - target).norm(), 1e-9);
  // Ends in B's middle opposite the target.
  EXPECT_LT(SegmentDistance(samples.back(), Fork, TipB), 1.5);
  EXPECT_LT((samples.back() - middleB).norm(), 4.0);
  EXPECT_LT(result.TargetEndDistance, 9.5);

  parameters.Target = std::array<double, 3>{ 0.0, 0.0, -20.0 };
  EXPECT_THROW(lumen::path::ComputePath(Surface, parameters), lumen::ParameterError);
}

TEST_F(BranchPath, AllBranchesWritesOneLinePerTipWithBranchId)
{
  lumen::path::PathParameters parameters;
  parameters.AllBranches = true;
  const auto result = lumen::path::ComputePath(Surface, parameters);
  EXPECT_EQ(result.Paths, 2);
  ASSERT_EQ(result.Path->GetNumberOfLines(), 2);
  vtkDataArray* ids = result.Path->GetCellData()->GetArray("BranchId");
  ASSERT_NE(ids, nullptr);
  std::set<int> seen{ static_cast<int>(ids->GetTuple1(0)), static_cast<int>(ids->GetTuple1(1)) };
  EXPECT_EQ(seen, (std::set<int>{ 0, 1 }));
  // The two lines end at the two tips.
  std::set<char> tips;
  auto it = vtk::TakeSmartPointer(result.Path->GetLines()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* cell = nullptr;
    it->GetCurrentCell(size, cell);
    double x[3];
    result.Path->GetPoint(cell[size - 1], x);
    const Vector3d end(x);
    tips.insert((end - TipA).norm() < 4.0 ? 'A' : (end - TipB).norm() < 4.0 ? 'B' : '?');
  }
  EXPECT_EQ(tips, (std::set<char>{ 'A', 'B' }));
  ExpectInside(Surface, Points(result.Path));
}

TEST_F(BranchPath, UnmetClearanceIsAWarningUnlessStrict)
{
  lumen::path::PathParameters parameters;
  parameters.MinimumClearanceRatio = 1.0; // the wall distance of the centroids themselves
  parameters.MaximumRefinements = 2;
  const auto result = lumen::path::ComputePath(Surface, parameters);
  ASSERT_GT(result.Path->GetNumberOfPoints(), 0);
  const bool warned = std::any_of(result.Warnings.begin(), result.Warnings.end(),
    [](const std::string& w) {
      return w.find("arc length") != std::string::npos && w.find("reached") != std::string::npos;
    });
  EXPECT_TRUE(warned);
  ExpectInside(Surface, Points(result.Path));
  parameters.Strict = true;
  EXPECT_THROW(lumen::path::ComputePath(Surface, parameters), lumen::Error);
}

TEST(BranchPathParameters, TargetAllBranchesAndStrictRoundTripThroughJson)
{
  lumen::path::PathParameters parameters;
  parameters.Target = std::array<double, 3>{ 1.0, 2.0, 3.0 };
  parameters.AllBranches = true;
  parameters.Strict = true;
  const auto back = lumen::path::PathParameters::FromJson(parameters.ToJson(), "test");
  ASSERT_TRUE(back.Target);
  EXPECT_EQ(*back.Target, *parameters.Target);
  EXPECT_TRUE(back.AllBranches);
  EXPECT_TRUE(back.Strict);
}

TEST(BranchPathTube, AStraightTubeKeepsTheMarch)
{
  // One tube: the route finds a single tip, and the adaptive march is used as before.
  vtkNew<vtkImageData> image;
  image->SetOrigin(-8.0, -8.0, -5.0);
  image->SetSpacing(0.5, 0.5, 0.5);
  image->SetDimensions(33, 33, 111);
  image->AllocateScalars(VTK_FLOAT, 1);
  for (int k = 0; k < 111; ++k)
  {
    for (int j = 0; j < 33; ++j)
    {
      for (int i = 0; i < 33; ++i)
      {
        const Vector3d p(-8.0 + 0.5 * i, -8.0 + 0.5 * j, -5.0 + 0.5 * k);
        *static_cast<float*>(image->GetScalarPointer(i, j, k)) = static_cast<float>(
          4.0 - SegmentDistance(p, Vector3d(0.0, 0.0, 0.0), Vector3d(0.0, 0.0, 45.0)));
      }
    }
  }
  vtkNew<vtkFlyingEdges3D> surface;
  surface->SetInputData(image);
  surface->SetValue(0, 0.0);
  surface->Update();
  lumen::path::PathParameters parameters;
  const auto result = lumen::path::ComputePath(surface->GetOutput(), parameters);
  EXPECT_EQ(result.Method, "march");
  EXPECT_EQ(result.Paths, 1);
}
