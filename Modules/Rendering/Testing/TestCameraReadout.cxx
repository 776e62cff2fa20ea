// The camera readout: yaw, pitch and roll of poses whose angles are known by construction (the
// patient's axes), the arc length and fraction on a straight path, the wall distance and local
// radius in a tube of known radius, and the status line's exact text.
#include "lumenCameraReadout.h"
#include "lumenCollision.h"
#include "lumenCoverageTestMeshes.h"
#include "lumenWalkThrough.h"

#include <gtest/gtest.h>

#include <vtkPointData.h>

#include <cmath>

using lumen::rendering::CameraPose;
using lumen::rendering::CameraReadout;
using lumen::rendering::ComputeReadout;

namespace
{

/// A pose looking along `direction` with `up` (orthogonalised), at `position`.
CameraPose Pose(const Eigen::Vector3d& direction, const Eigen::Vector3d& up,
  const Eigen::Vector3d& position = Eigen::Vector3d::Zero())
{
  const Eigen::Vector3d x = direction.normalized();
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = (up - up.dot(x) * x).normalized();
  m.col(2) = m.col(0).cross(m.col(1));
  CameraPose pose;
  pose.Position = position;
  pose.Orientation = Eigen::Quaterniond(m);
  return pose;
}

void ExpectAngles(const CameraPose& pose, double yaw, double pitch, double roll)
{
  const CameraReadout readout = ComputeReadout(pose, nullptr, nullptr);
  EXPECT_NEAR(readout.Yaw, yaw, 1e-9);
  EXPECT_NEAR(readout.Pitch, pitch, 1e-9);
  EXPECT_NEAR(readout.Roll, roll, 1e-9);
}

} // namespace

TEST(CameraReadout, AnglesOfPosesAlongThePatientsAxes)
{
  const Eigen::Vector3d L = Eigen::Vector3d::UnitX(), P = Eigen::Vector3d::UnitY(),
                        S = Eigen::Vector3d::UnitZ();
  ExpectAngles(Pose(-S, -P), 0, 0, 0);         // toward the feet, anterior up: the reference
  ExpectAngles(Pose(L, -P), 90, 0, 0);         // toward the patient's left
  ExpectAngles(Pose(-L, -P), -90, 0, 0);       // toward the patient's right
  ExpectAngles(Pose(S, -P), 180, 0, 0);        // toward the head (not -180)
  ExpectAngles(Pose(-S - P, S - P), 0, 45, 0); // down and anterior, looking up by 45 degrees
  ExpectAngles(Pose(-S + P, -S - P), 0, -45, 0);
  ExpectAngles(Pose(-S, -L), 0, 0, 90); // the camera turned clockwise: its up to the right
  ExpectAngles(Pose(-S, L), 0, 0, -90);
  ExpectAngles(Pose(-S, P), 0, 0, 180);
  // Pitched up by 90 from the reference, the camera looks anterior with the head up; at pitch
  // +-90 the turn about the view goes into yaw.
  ExpectAngles(Pose(-P, S), 0, 90, 0);
  ExpectAngles(Pose(-P, -S), 180, 90, 0);
  ExpectAngles(Pose(-P, L), -90, 90, 0);
  ExpectAngles(Pose(P, -S), 0, -90, 0);
  ExpectAngles(Pose(P, S), 180, -90, 0);
  // The angles turn the reference like the walk-through's keyframes do.
  for (double yaw : { -170.0, -60.0, 0.0, 35.0, 150.0 })
  {
    for (double pitch : { -80.0, -10.0, 0.0, 20.0, 85.0 })
    {
      for (double roll : { -120.0, 0.0, 45.0, 179.0 })
      {
        CameraPose pose;
        pose.Orientation = lumen::rendering::OrientationFromReadoutAngles(yaw, pitch, roll);
        ExpectAngles(pose, yaw, pitch, roll);
        // Pitch is the elevation of the view toward anterior.
        EXPECT_NEAR(pose.Direction().dot(-P), std::sin(pitch * M_PI / 180), 1e-12);
      }
    }
  }
}

TEST(CameraReadout, ArcLengthAndFractionOnAStraightPath)
{
  // From x = 5 to 95 along +x: arc length x - 5, length 90.
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(5.0, 95.0, 1.0);
  const lumen::rendering::WalkThrough walk(path);
  ASSERT_DOUBLE_EQ(walk.GetLength(), 90.0);
  for (double x : { 5.0, 23.25, 50.0, 94.5 })
  {
    const CameraReadout readout = ComputeReadout(
      Pose(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), { x, 3.0, -2.0 }), nullptr, &walk);
    EXPECT_NEAR(readout.ArcLength, x - 5.0, 1e-9);
    EXPECT_NEAR(readout.Fraction, (x - 5.0) / 90.0, 1e-12);
    EXPECT_EQ(readout.WallDistance, -1);
    EXPECT_EQ(readout.LocalRadius, -1);
  }
  // Before the start and past the end: the ends.
  EXPECT_DOUBLE_EQ(
    ComputeReadout(
      Pose(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), { -20.0, 0.0, 0.0 }), nullptr, &walk)
      .Fraction,
    0.0);
  EXPECT_DOUBLE_EQ(
    ComputeReadout(
      Pose(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), { 120.0, 0.0, 0.0 }), nullptr, &walk)
      .Fraction,
    1.0);
}

TEST(CameraReadout, WallDistanceAndRadiusInATubeOfKnownRadius)
{
  constexpr double Radius = 10.0;
  constexpr int Sides = 128;
  vtkSmartPointer<vtkPolyData> tube = lumen::test::MakeTube(100.0, Radius, 51, Sides);
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(5.0, 95.0, 1.0, Radius);
  const lumen::rendering::WallCollision withPath(tube, path);
  const lumen::rendering::WallCollision withoutPath(tube);
  // The polygon's sides lie between r cos(pi / sides) and r from the axis.
  const double slack = Radius * (1.0 - std::cos(M_PI / Sides)) + 1e-5; // float points
  for (double offset : { 0.0, 3.0, 7.5 })
  {
    const CameraPose pose =
      Pose(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), { 50.0, 0.0, offset });
    const CameraReadout readout = ComputeReadout(pose, &withPath, nullptr);
    EXPECT_NEAR(readout.WallDistance, Radius - offset, slack) << offset;
    EXPECT_DOUBLE_EQ(readout.LocalRadius, Radius); // the path's Radius array
    EXPECT_EQ(readout.ArcLength, -1);
    EXPECT_EQ(readout.Fraction, -1);
    // Without a path: half the chord through the camera across the nearest wall.
    EXPECT_NEAR(ComputeReadout(pose, &withoutPath, nullptr).LocalRadius, Radius, slack) << offset;
  }
}

TEST(CameraReadout, FormatsOneLineOfTheKnownParts)
{
  CameraReadout readout;
  readout.Position = { 12.34, -45.62, 78.9 };
  readout.Yaw = 12.2;
  readout.Pitch = -3.4;
  readout.Roll = -0.3; // rounds to 0, written without a sign
  EXPECT_EQ(lumen::rendering::FormatReadout(readout),
    "Position <12.3, -45.6, 78.9> mm LPS \u00b7 yaw 12\u00b0 pitch -3\u00b0 roll 0\u00b0");
  readout.ArcLength = 123.44;
  readout.Fraction = 0.452;
  readout.WallDistance = 3.21;
  readout.LocalRadius = 8.08;
  EXPECT_EQ(lumen::rendering::FormatReadout(readout, 29.7),
    "Position <12.3, -45.6, 78.9> mm LPS \u00b7 yaw 12\u00b0 pitch -3\u00b0 roll 0\u00b0 \u00b7 "
    "arc 123.4 mm (45 %) \u00b7 wall 3.2 mm \u00b7 radius 8.1 mm \u00b7 30 fps");
}
