#include "lumenCameraReadout.h"

#include "lumenCollision.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lumen
{
namespace rendering
{

namespace
{

constexpr double Pi = 3.14159265358979323846;
constexpr double Degrees = 180.0 / Pi;

/// `value` with `digits` decimals, without a minus sign on a value that rounds to zero.
std::string Fixed(double value, int digits)
{
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  std::string result(text);
  if (result[0] == '-' && result.find_first_not_of("-0.") == std::string::npos)
  {
    result.erase(0, 1);
  }
  return result;
}

} // namespace

Eigen::Quaterniond ReadoutReferenceOrientation()
{
  // Columns: the camera's forward (-S), up (-P, anterior) and right (-L, the patient's right).
  Eigen::Matrix3d m;
  m.col(0) = -Eigen::Vector3d::UnitZ();
  m.col(1) = -Eigen::Vector3d::UnitY();
  m.col(2) = -Eigen::Vector3d::UnitX();
  return Eigen::Quaterniond(m);
}

Eigen::Quaterniond OrientationFromReadoutAngles(double yaw, double pitch, double roll)
{
  const Eigen::Quaterniond offset(Eigen::AngleAxisd(yaw / Degrees, Eigen::Vector3d::UnitY()) *
    Eigen::AngleAxisd(pitch / Degrees, Eigen::Vector3d::UnitZ()) *
    Eigen::AngleAxisd(roll / Degrees, Eigen::Vector3d::UnitX()));
  return (ReadoutReferenceOrientation() * offset).normalized();
}

CameraReadout ComputeReadout(
  const CameraPose& pose, const WallCollision* collision, const WalkThrough* walk)
{
  CameraReadout readout;
  readout.Position = pose.Position;
  // The offset from the reference is Ry(yaw) Rz(pitch) Rx(roll); its forward column is
  // (cos yaw cos pitch, sin pitch, -sin yaw cos pitch).
  const Eigen::Matrix3d m =
    (ReadoutReferenceOrientation().conjugate() * pose.Orientation.normalized()).toRotationMatrix();
  const Eigen::Vector3d forward = m.col(0);
  // atan2 rather than asin: exact near +-90 degrees, where asin loses half the digits.
  const double level = std::hypot(forward.x(), forward.z());
  const double pitch = std::atan2(forward.y(), level);
  double yaw = 0.0, roll = 0.0;
  if (level > 1e-6)
  {
    yaw = std::atan2(-forward.z(), forward.x());
    const Eigen::Matrix3d rest = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix()
                                   .transpose() *
      m;
    roll = std::atan2(rest(2, 1), rest(1, 1));
  }
  else
  {
    // Gimbal lock: all the turn about the view axis goes into yaw. The up column of
    // Ry(yaw) Rz(+-90) is -+(cos yaw, 0, -sin yaw).
    const Eigen::Vector3d up = m.col(1);
    yaw = pitch > 0 ? std::atan2(up.z(), -up.x()) : std::atan2(-up.z(), up.x());
  }
  // atan2 gives [-180, 180]: -180 is written as 180.
  readout.Yaw = (yaw <= -Pi + 1e-12 ? yaw + 2 * Pi : yaw) * Degrees;
  readout.Pitch = pitch * Degrees;
  readout.Roll = (roll <= -Pi + 1e-12 ? roll + 2 * Pi : roll) * Degrees;
  if (walk)
  {
    readout.ArcLength = walk->NearestArcLength(pose.Position);
    readout.Fraction = readout.ArcLength / walk->GetLength();
  }
  if (collision)
  {
    readout.WallDistance = collision->Query(pose.Position).Distance;
    readout.LocalRadius = collision->LocalRadius(pose.Position);
  }
  return readout;
}

std::string FormatReadout(const CameraReadout& readout, double fps)
{
  const std::string dot = " \u00b7 ";
  const std::string degree = "\u00b0";
  std::string line = "Position <" + Fixed(readout.Position.x(), 1) + ", " +
    Fixed(readout.Position.y(), 1) + ", " + Fixed(readout.Position.z(), 1) + "> mm LPS" + dot +
    "yaw " + Fixed(readout.Yaw, 0) + degree + " pitch " + Fixed(readout.Pitch, 0) + degree +
    " roll " + Fixed(readout.Roll, 0) + degree;
  if (readout.ArcLength >= 0)
  {
    line += dot + "arc " + Fixed(readout.ArcLength, 1) + " mm";
    if (readout.Fraction >= 0)
    {
      line += " (" + Fixed(100.0 * readout.Fraction, 0) + " %)";
    }
  }
  if (readout.WallDistance >= 0)
  {
    line += dot + "wall " + Fixed(readout.WallDistance, 1) + " mm";
  }
  if (readout.LocalRadius >= 0)
  {
    line += dot + "radius " + Fixed(readout.LocalRadius, 1) + " mm";
  }
  if (fps >= 0)
  {
    line += dot + Fixed(fps, 0) + " fps";
  }
  return line;
}

} // namespace rendering
} // namespace lumen
