// Coverage against known answers: a straight tube seen from its axis (the seen band of wall
// follows from the field of view and the viewing distance), a blind side pocket that stays unseen
// from the axis until the unseen patches are visited, and the ray-cast and depth-buffer methods
// against each other (the latter renders: run under xvfb-run -a), and the ray cast's line-of-sight
// test against the first hit of a vtkStaticCellLocator ray.
#include "lumenCoverage.h"
#include "lumenCoverageTestMeshes.h"
#include "lumenError.h"
#include "lumenOffscreenWindow.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkMath.h>
#include <vtkRenderWindow.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <set>

using lumen::rendering::ViewPose;
using lumen::rendering::Coverage;
using lumen::rendering::CoverageParameters;
using lumen::rendering::PathDirection;
using lumen::rendering::VisibilityMethod;

namespace
{
constexpr double Length = 200.0;
constexpr double Radius = 10.0;

/// 1 mm rings of 64 sides: the seen band's ends are known to about half a ring.
vtkSmartPointer<vtkPolyData> Tube()
{
  return lumen::test::MakeTube(Length, Radius, 201, 64);
}

double TotalTubeArea()
{
  return 2 * M_PI * Radius * Length + 2 * M_PI * Radius * Radius;
}

/// Wall a camera on the axis sees ahead of it: from where the cone's edge meets the wall to where
/// the wall is at the viewing distance.
double NearestSeen(double fov)
{
  return Radius / std::tan(vtkMath::RadiansFromDegrees(0.5 * fov));
}

double FarthestSeen(double distance)
{
  return std::sqrt(distance * distance - Radius * Radius);
}

ViewPose AxisPose(double x, double direction)
{
  ViewPose pose;
  pose.Position = { x, 0, 0 };
  pose.FocalPoint = { x + direction, 0, 0 };
  pose.ViewUp = { 0, 0, 1 };
  return pose;
}

/// Area of the cells in `cells` whose centroid is beyond the pocket's neck.
double PocketArea(Coverage& coverage, const std::vector<unsigned char>* only = nullptr)
{
  const lumen::test::PocketGeometry g;
  double area = 0.0;
  for (size_t c = 0; c < coverage.GetAreas().size(); ++c)
  {
    if (coverage.GetCentroids()[c][1] > g.NeckEnd && (!only || (*only)[c]))
    {
      area += coverage.GetAreas()[c];
    }
  }
  return area;
}

/// Area both visible sets share over the area of their union.
double AreaJaccard(
  Coverage& coverage, const std::vector<vtkIdType>& a, const std::vector<vtkIdType>& b)
{
  const std::set<vtkIdType> sa(a.begin(), a.end()), sb(b.begin(), b.end());
  double both = 0.0, either = 0.0;
  for (vtkIdType c : sa)
  {
    either += coverage.GetAreas()[c];
    both += sb.count(c) ? coverage.GetAreas()[c] : 0.0;
  }
  for (vtkIdType c : sb)
  {
    either += sa.count(c) ? 0.0 : coverage.GetAreas()[c];
  }
  return either > 0.0 ? both / either : 1.0;
}
} // namespace

TEST(Coverage, ParametersOutOfRangeNameTheParameter)
{
  CoverageParameters p;
  p.FieldOfView = 20;
  try
  {
    p.Validate();
    FAIL() << "fov 20 accepted";
  }
  catch (const lumen::ParameterError& e)
  {
    EXPECT_EQ(e.GetParameter(), "fov");
  }
  p = {};
  p.ViewingDistance = 0;
  try
  {
    p.Validate();
    FAIL() << "distance 0 accepted";
  }
  catch (const lumen::ParameterError& e)
  {
    EXPECT_EQ(e.GetParameter(), "distance");
  }
  vtkNew<vtkPolyData> empty;
  EXPECT_THROW(Coverage{ empty }, lumen::Error);
}

TEST(Coverage, TubeFromOnePoseSeesTheBandTheConeAndDistanceAllow)
{
  Coverage coverage(Tube());
  const double x = 20.0;
  coverage.Update(AxisPose(x, 1.0));
  const double band = FarthestSeen(60.0) - NearestSeen(110.0);
  const double expected = 2 * M_PI * Radius * band / TotalTubeArea();
  const double ring = 2 * M_PI * Radius * 1.0 / TotalTubeArea(); // one ring of triangles
  EXPECT_NEAR(coverage.GetFigures().AreaFraction(), expected, ring);
  // Nothing behind the camera or beyond the distance.
  for (size_t c = 0; c < coverage.GetSeen().size(); ++c)
  {
    const double cx = coverage.GetCentroids()[c][0];
    if (coverage.GetSeen()[c])
    {
      EXPECT_GE(cx, x + NearestSeen(110.0) - 1.0);
      EXPECT_LE(cx, x + FarthestSeen(60.0) + 1.0);
    }
  }
  // A narrower cone and a shorter distance shrink the band as the formula says.
  CoverageParameters narrow;
  narrow.FieldOfView = 60.0;
  narrow.ViewingDistance = 30.0;
  Coverage second(Tube(), narrow);
  second.Update(AxisPose(x, 1.0));
  const double narrowBand = FarthestSeen(30.0) - NearestSeen(60.0);
  EXPECT_NEAR(
    second.GetFigures().AreaFraction(), 2 * M_PI * Radius * narrowBand / TotalTubeArea(), ring);
}

TEST(Coverage, TubeWalkThroughOneWayBackAndBoth)
{
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(10.0, 190.0, 2.0);
  const double ring = 2 * M_PI * Radius * 1.0 / TotalTubeArea();
  // One way: from 10 + the cone's reach to the far end, and the far cap (10 mm from the last pose,
  // all of it inside the cone and the distance); the near cap is behind every camera.
  const double oneWay =
    (2 * M_PI * Radius * (Length - 10.0 - NearestSeen(110.0)) + M_PI * Radius * Radius) /
    TotalTubeArea();
  Coverage forward(Tube());
  forward.Update(lumen::rendering::PathPoses(path, PathDirection::Forward));
  EXPECT_NEAR(forward.GetFigures().AreaFraction(), oneWay, ring);
  Coverage backward(Tube());
  backward.Update(lumen::rendering::PathPoses(path, PathDirection::Backward));
  EXPECT_NEAR(backward.GetFigures().AreaFraction(), oneWay, ring); // the same, mirrored
  Coverage both(Tube());
  both.Update(lumen::rendering::PathPoses(path, PathDirection::Both));
  EXPECT_NEAR(both.GetFigures().AreaFraction(), 1.0, 1e-9);
  EXPECT_EQ(both.GetFigures().SeenTriangles, both.GetFigures().Triangles);
  EXPECT_GT(forward.GetFigures().TriangleFraction(), 0.0);

  vtkSmartPointer<vtkPolyData> coloured = forward.GetSeenSurface();
  vtkDataArray* seen = coloured->GetCellData()->GetArray("Seen");
  ASSERT_NE(seen, nullptr);
  ASSERT_EQ(seen->GetNumberOfTuples(), coloured->GetNumberOfCells());
  double sum = 0.0;
  for (vtkIdType c = 0; c < seen->GetNumberOfTuples(); ++c)
  {
    sum += seen->GetTuple1(c);
  }
  EXPECT_EQ(sum, forward.GetFigures().SeenTriangles);
}

TEST(Coverage, SidePocketStaysUnseenUntilItsPatchIsVisited)
{
  const lumen::test::PocketGeometry g;
  vtkSmartPointer<vtkPolyData> surface = lumen::test::MakePocketTube(g);
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(5.0, 115.0, 1.0);
  Coverage coverage(surface);
  coverage.Update(lumen::rendering::PathPoses(path, PathDirection::Both));
  const double pocket = PocketArea(coverage);
  ASSERT_GT(pocket, 200.0); // most of a sphere of radius 5
  EXPECT_EQ(PocketArea(coverage, &coverage.GetSeen()), 0.0);
  // The tube's wall is all seen both ways; what is left is the pocket (and its neck).
  const std::vector<lumen::rendering::UnseenPatch> patches =
    lumen::rendering::FindUnseenPatches(coverage, 1.0);
  ASSERT_FALSE(patches.empty());
  EXPECT_GT(patches.front().Centroid[1], g.NeckEnd - 3.0);
  EXPECT_NEAR(patches.front().Centroid[0], g.PocketX, 1.0);
  EXPECT_GE(patches.front().Area, pocket);

  const lumen::rendering::VisitResult visits = lumen::rendering::VisitUnseenPatches(coverage, path);
  EXPECT_GE(visits.PatchesVisited, 1);
  EXPECT_EQ(visits.PatchesVisited, static_cast<int>(visits.Poses.size()));
  EXPECT_GE(PocketArea(coverage, &coverage.GetSeen()), 0.99 * pocket);
  EXPECT_TRUE(lumen::rendering::FindUnseenPatches(coverage, 1.0).empty());
  EXPECT_GT(coverage.GetFigures().AreaFraction(), 0.995);
}

TEST(Coverage, DepthBufferAgreesWithRayCast)
{
  vtkSmartPointer<vtkPolyData> surface = lumen::test::MakePocketTube();
  Coverage coverage(surface);
  vtkSmartPointer<vtkRenderWindow> window = lumen::test::NewOffscreenWindow(64, 64);
  coverage.SetRenderWindow(window);
  std::vector<ViewPose> poses{ AxisPose(20.0, 1.0), AxisPose(100.0, -1.0) };
  // Looking across the tube into the pocket's neck, and from inside the pocket.
  ViewPose across;
  across.Position = { 60, -5, 0 };
  across.FocalPoint = { 60, 10, 0 };
  poses.push_back(across);
  ViewPose inside;
  inside.Position = { 60, 23, 0 };
  inside.FocalPoint = { 64, 26, 0 };
  poses.push_back(inside);
  for (const ViewPose& pose : poses)
  {
    coverage.SetMethod(VisibilityMethod::RayCast);
    const std::vector<vtkIdType> rays = coverage.Visible(pose);
    coverage.SetMethod(VisibilityMethod::DepthBuffer);
    const std::vector<vtkIdType> pixels = coverage.Visible(pose);
    ASSERT_GT(rays.size(), 100u);
    const double agreement = AreaJaccard(coverage, rays, pixels);
    std::cout << "ray cast vs depth buffer: " << rays.size() << " vs " << pixels.size()
              << " triangles, area agreement " << agreement << "\n";
    EXPECT_GT(agreement, 0.97) << "pose at " << pose.Position[0] << ", " << pose.Position[1];
  }
  // The tube's known answer holds for the depth buffer too.
  Coverage tube(Tube());
  tube.SetRenderWindow(window);
  tube.SetMethod(VisibilityMethod::DepthBuffer);
  tube.Update(AxisPose(20.0, 1.0));
  const double band = FarthestSeen(60.0) - NearestSeen(110.0);
  EXPECT_NEAR(tube.GetFigures().AreaFraction(), 2 * M_PI * Radius * band / TotalTubeArea(),
    2 * M_PI * Radius * 1.0 / TotalTubeArea());
}

TEST(Coverage, RayCastDecidesAsTheCellLocatorsFirstHit)
{
  // The reference: a vtkStaticCellLocator ray (Coverage::CastRay) from the camera a little past
  // each candidate's centroid; seen when the first wall it meets is the triangle itself, or is
  // met within 1e-4 of the distance from its centroid.
  vtkSmartPointer<vtkPolyData> surface = lumen::test::MakePocketTube();
  Coverage coverage(surface);
  const CoverageParameters& parameters = coverage.GetParameters();
  const double cosHalf = std::cos(vtkMath::RadiansFromDegrees(0.5 * parameters.FieldOfView));
  std::vector<ViewPose> poses{ AxisPose(20.0, 1.0), AxisPose(100.0, -1.0) };
  ViewPose across;
  across.Position = { 60, -5, 0 };
  across.FocalPoint = { 60, 10, 0 };
  poses.push_back(across);
  ViewPose inside;
  inside.Position = { 60, 23, 0 };
  inside.FocalPoint = { 64, 26, 0 };
  poses.push_back(inside);
  for (const ViewPose& pose : poses)
  {
    std::array<double, 3> view;
    for (int k = 0; k < 3; ++k)
    {
      view[k] = pose.FocalPoint[k] - pose.Position[k];
    }
    vtkMath::Normalize(view.data());
    std::vector<vtkIdType> expected;
    size_t hidden = 0;
    for (size_t c = 0; c < coverage.GetAreas().size(); ++c)
    {
      const auto& centroid = coverage.GetCentroids()[c];
      std::array<double, 3> d, to;
      for (int k = 0; k < 3; ++k)
      {
        d[k] = centroid[k] - pose.Position[k];
        to[k] = pose.Position[k] + 1.001 * d[k];
      }
      const double distance = std::sqrt(vtkMath::Dot(d.data(), d.data()));
      if (coverage.GetAreas()[c] <= 0.0 || distance > parameters.ViewingDistance ||
        vtkMath::Dot(d.data(), view.data()) < cosHalf * distance ||
        vtkMath::Dot(d.data(), coverage.GetNormals()[c].data()) <= 0.0)
      {
        continue;
      }
      std::array<double, 3> hit = centroid;
      const vtkIdType first = coverage.CastRay(pose.Position, to, &hit);
      const double miss2 = vtkMath::Distance2BetweenPoints(hit.data(), centroid.data());
      if (first == static_cast<vtkIdType>(c) || (first >= 0 && miss2 <= 1e-8 * distance * distance))
      {
        expected.push_back(static_cast<vtkIdType>(c));
      }
      else
      {
        ++hidden;
      }
    }
    const std::vector<vtkIdType> visible = coverage.Visible(pose);
    std::cout << visible.size() << " seen, " << hidden << " hidden candidates\n";
    EXPECT_GT(visible.size(), 100u);
    EXPECT_EQ(visible, expected) << "pose at " << pose.Position[0] << ", " << pose.Position[1];
  }
}
