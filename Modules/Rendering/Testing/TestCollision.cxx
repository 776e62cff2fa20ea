// WallLocator against vtkStaticCellLocator (same closest points and segment hits), and
// WallCollision::Move in a straight tube whose wall is known: it stops at the clearance, slides
// along the wall when pushed diagonally, never crosses it, and sets the clearance from the
// local radius (path Radius or the chord estimate).
#include "lumenCollision.h"
#include "lumenError.h"
#include "lumenTubeMesh.h"

#include <gtest/gtest.h>

#include <vtkCubeSource.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkStaticCellLocator.h>

#include <cmath>
#include <random>

using lumen::rendering::CollisionParameters;
using lumen::rendering::MoveResult;
using lumen::rendering::WallCollision;
using lumen::rendering::WallLocator;

namespace
{

constexpr double Radius = 10.0;
constexpr int Sides = 96;

// A tube of radius 10 along z from 0 to 100; its wall's facets are (R cos(pi/96)) from the axis.
vtkSmartPointer<vtkPolyData> StraightTube()
{
  return lumen::test::MakeTube(
    lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 100 }), 0, 1, 101, Sides, Radius);
}

// The axis as a path with a constant Radius array.
vtkSmartPointer<vtkPolyData> AxisPath(double radius)
{
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> radii;
  radii->SetName("Radius");
  lines->InsertNextCell(101);
  for (int i = 0; i <= 100; ++i)
  {
    lines->InsertCellPoint(points->InsertNextPoint(0, 0, i));
    radii->InsertNextValue(radius);
  }
  vtkNew<vtkPolyData> path;
  path->SetPoints(points);
  path->SetLines(lines);
  path->GetPointData()->AddArray(radii);
  return path;
}

double FacetDistance()
{
  return Radius * std::cos(3.14159265358979323846 / Sides);
}

} // namespace

TEST(WallLocator, MatchesVtkStaticCellLocatorOnTrianglesAndQuads)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0, 0, 50);
  sphere->SetRadius(7.0);
  sphere->SetThetaResolution(40);
  sphere->SetPhiResolution(30);
  sphere->Update();
  vtkNew<vtkCubeSource> cube; // quads: triangulated by the locator
  cube->SetCenter(0, 0, 50);
  cube->SetXLength(20);
  cube->SetYLength(12);
  cube->SetZLength(30);
  cube->Update();
  const vtkSmartPointer<vtkPolyData> tube = StraightTube();
  for (vtkPolyData* surface : { tube.GetPointer(), sphere->GetOutput(), cube->GetOutput() })
  {
    WallLocator locator(surface);
    vtkNew<vtkStaticCellLocator> reference;
    reference->SetDataSet(surface);
    reference->BuildLocator();
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(-15.0, 15.0);
    for (int i = 0; i < 300; ++i)
    {
      const Eigen::Vector3d x(u(random), u(random), 50.0 + 4.0 * u(random));
      Eigen::Vector3d closest;
      vtkNew<vtkGenericCell> cell;
      vtkIdType cellId = -1;
      int subId = 0;
      double distance2 = 0.0;
      reference->FindClosestPoint(x.data(), closest.data(), cell, cellId, subId, distance2);
      const auto wall = locator.FindClosestPoint(x);
      ASSERT_NEAR(wall.Distance, std::sqrt(distance2), 1e-9) << "point " << i;
      EXPECT_NEAR((wall.Point - x).norm(), wall.Distance, 1e-9);
      EXPECT_NEAR(wall.Normal.norm(), 1.0, 1e-12);
    }
  }
}

TEST(WallLocator, ExactOnTheTubesAxisWhereTheWholeRingIsEquallyNear)
{
  // On the axis every facet of a ring is nearly equally far (the worst case of the search): the
  // distance is still the exact minimum over all triangles.
  const double pi = 3.14159265358979323846;
  const auto helix = lumen::test::Helix(40, 30);
  const vtkSmartPointer<vtkPolyData> tubes[] = { StraightTube(),
    lumen::test::MakeTube(helix, 0, pi, 300, 200, 10.0) };
  for (vtkPolyData* surface : tubes)
  {
    WallLocator locator(surface);
    vtkNew<vtkStaticCellLocator> reference;
    reference->SetDataSet(surface);
    reference->BuildLocator();
    for (int i = 0; i < 50; ++i)
    {
      const double u = 0.1 + 0.8 * i / 49.0;
      const Eigen::Vector3d x =
        surface == tubes[0] ? Eigen::Vector3d(0, 0, 100 * u) : Eigen::Vector3d(helix(pi * u));
      Eigen::Vector3d closest;
      vtkNew<vtkGenericCell> cell;
      vtkIdType cellId = -1;
      int subId = 0;
      double distance2 = 0.0;
      reference->FindClosestPoint(x.data(), closest.data(), cell, cellId, subId, distance2);
      const auto wall = locator.FindClosestPoint(x);
      ASSERT_NEAR(wall.Distance, std::sqrt(distance2), 1e-9) << "point " << i;
      EXPECT_NEAR((wall.Point - x).norm(), wall.Distance, 1e-9);
    }
  }
}

TEST(WallLocator, ToleranceBoundsTheDistanceAndNearWallsStayExact)
{
  // Points on the helix tube's axis and off it: with a relative tolerance the answer is a wall
  // point at most (1 + tolerance) times as far as the exact closest one, and exactly it when the
  // wall is nearer than exactWithin. A tolerance that changes nothing would pass the first check
  // only, so the axis points also check that some answer is not the exact one.
  const double pi = 3.14159265358979323846;
  const auto helix = lumen::test::Helix(40, 30);
  const vtkSmartPointer<vtkPolyData> tube = lumen::test::MakeTube(helix, 0, pi, 600, 400, 10.0);
  WallLocator locator(tube);
  const double tolerance = 0.01;
  const double exactWithin = 4.0;
  int approximated = 0;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 400; ++i)
  {
    const double t = pi * (0.1 + 0.8 * u(random));
    const Eigen::Vector3d tangent = (helix(t + 1e-6) - helix(t - 1e-6)).normalized();
    const Eigen::Vector3d a = tangent.unitOrthogonal();
    const double r = i < 100 ? 0.0 : 9.9 * std::sqrt(u(random));
    const double angle = 2 * pi * u(random);
    const Eigen::Vector3d x =
      helix(t) + r * (std::cos(angle) * a + std::sin(angle) * tangent.cross(a));
    const lumen::rendering::WallPoint exact = locator.FindClosestPoint(x);
    const lumen::rendering::WallPoint near = locator.FindClosestPoint(x, tolerance, exactWithin);
    ASSERT_LE(near.Distance, (1.0 + tolerance) * exact.Distance + 1e-12) << "point " << i;
    ASSERT_GE(near.Distance, exact.Distance - 1e-12);
    EXPECT_NEAR((near.Point - x).norm(), near.Distance, 1e-9);
    if (exact.Distance < exactWithin)
    {
      ASSERT_EQ(near.Triangle, exact.Triangle) << "point " << i;
      ASSERT_NEAR(near.Distance, exact.Distance, 1e-12);
    }
    approximated += near.Distance > exact.Distance + 1e-9 ? 1 : 0;
  }
  EXPECT_GT(approximated, 0);
}

TEST(WallLocator, NormalIsTheTrianglesAndSegmentHitsTheWall)
{
  auto tube = StraightTube();
  WallLocator locator(tube);
  // The tube's triangles face outwards: at a point inside, the normal points from the axis.
  const Eigen::Vector3d x(3.0, -2.0, 40.0);
  const auto wall = locator.FindClosestPoint(x);
  const Eigen::Vector3d radial(wall.Point.x(), wall.Point.y(), 0.0);
  EXPECT_GT(wall.Normal.dot(radial.normalized()), 0.99);
  // From the axis toward +y the wall is between the facet distance and the radius.
  double t = 0.0;
  ASSERT_TRUE(locator.IntersectSegment({ 0, 0, 40 }, { 0, 2, 0 }, 100.0, t));
  EXPECT_GE(2.0 * t, FacetDistance() - 1e-9);
  EXPECT_LE(2.0 * t, Radius + 1e-9);
  EXPECT_FALSE(locator.IntersectSegment({ 0, 0, 40 }, { 0, 1, 0 }, 5.0, t)); // too short
  EXPECT_THROW(WallLocator(vtkNew<vtkPolyData>()), lumen::Error);
}

TEST(WallCollision, ClearanceFollowsTheLocalRadius)
{
  auto tube = StraightTube();
  // From the path's Radius: min(2, 0.2 r).
  EXPECT_DOUBLE_EQ(WallCollision(tube, AxisPath(10.0)).RequiredClearance({ 1, 0, 30 }), 2.0);
  EXPECT_DOUBLE_EQ(WallCollision(tube, AxisPath(5.0)).RequiredClearance({ 1, 0, 30 }), 1.0);
  EXPECT_DOUBLE_EQ(WallCollision(tube, AxisPath(50.0)).RequiredClearance({ 1, 0, 30 }), 2.0);
  // Without a path: half the chord through the point along the wall normal.
  WallCollision chord(tube);
  EXPECT_NEAR(chord.LocalRadius({ 0, 0, 50 }), Radius, 0.01);
  EXPECT_NEAR(chord.LocalRadius({ 6, 1, 50 }), Radius, 0.01);
  // A parameter out of its range is refused by its key.
  const auto refusedAs = [&tube](const CollisionParameters& parameters) -> std::string
  {
    try
    {
      WallCollision invalid(tube, nullptr, parameters);
    }
    catch (const lumen::ParameterError& e)
    {
      return e.GetParameter();
    }
    return "(accepted)";
  };
  CollisionParameters bad;
  bad.ClearanceRatio = 2.0;
  EXPECT_EQ(refusedAs(bad), "clearance_ratio");
  CollisionParameters loose;
  loose.RelativeTolerance = 0.5;
  EXPECT_EQ(refusedAs(loose), "relative_tolerance");
}

TEST(WallCollision, StopsAtTheClearanceAndNeverCrosses)
{
  auto tube = StraightTube();
  WallCollision collision(tube, AxisPath(10.0));
  // A free move ends where it was going.
  const MoveResult free = collision.Move({ 0, 0, 50 }, { 3, 0, 51 });
  EXPECT_FALSE(free.Collided);
  EXPECT_LT((free.Position - Eigen::Vector3d(3, 0, 51)).norm(), 1e-12);
  // 1 mm steps toward +x: the wall there is a pair of facets (R - x) cos(pi/96) away.
  Eigen::Vector3d x(0, 0, 50);
  int collisions = 0;
  for (int i = 0; i < 12; ++i)
  {
    const MoveResult result = collision.Move(x, x + Eigen::Vector3d(1, 0, 0));
    collisions += result.Collided ? 1 : 0;
    x = result.Position;
    EXPECT_GE(result.Wall.Distance, 2.0 - 1e-3);
  }
  EXPECT_GT(collisions, 0);
  EXPECT_NEAR(collision.Query(x).Distance, 2.0, 1e-3);
  EXPECT_NEAR(x.z(), 50.0, 1e-9);
  // One 100 mm move toward the wall stops at the clearance too: it is cut into sub-steps.
  const MoveResult far = collision.Move({ 0, 0, 50 }, { 0, -100, 50 });
  EXPECT_TRUE(far.Collided);
  EXPECT_NEAR(far.Wall.Distance, 2.0, 1e-3);
  // Inside, the rest of the push slid it along the facet it met (-y points at a ridge).
  EXPECT_LT(far.Position.y(), -7.0);
  EXPECT_LT(std::hypot(far.Position.x(), far.Position.y()), Radius - 1.9);
}

TEST(WallCollision, SlidesAlongTheWallWhenPushedDiagonally)
{
  auto tube = StraightTube();
  WallCollision collision(tube, AxisPath(10.0));
  Eigen::Vector3d x = collision.Move({ 0, 0, 50 }, { 20, 0, 50 }).Position;
  ASSERT_NEAR(collision.Query(x).Distance, 2.0, 1e-3);
  // Pushed at 45 degrees into the wall: the into-wall half is removed, the axial half stays.
  const double h = std::sqrt(0.5);
  const MoveResult result = collision.Move(x, x + Eigen::Vector3d(h, 0, h));
  EXPECT_TRUE(result.Collided);
  EXPECT_NEAR(result.Position.z() - x.z(), h, 1e-9);
  EXPECT_NEAR(result.Wall.Distance, 2.0, 1e-3);
  EXPECT_NEAR(std::hypot(result.Position.x(), result.Position.y()), std::hypot(x.x(), x.y()), 1e-3);
}
