// Where the endoscope is, as the viewer's status line shows it: its position in the patient's
// frame (LPS, mm), its orientation as yaw, pitch and roll relative to the patient's axes, how far
// along the walk-through it is, and how close the wall is.
//
// The angles turn a reference pose into the camera's, in the walk-through keyframes' convention
// (lumenWalkThrough.h: yaw turns left about the view-up, then pitch looks up about the camera's
// right, then roll turns the camera clockwise as the viewer sees it, about the view direction).
// The reference pose is that of an endoscope passed through the mouth with the patient lying on
// the back: looking toward the feet (-S), anterior (-P) up, so the patient's right is on the
// right of the picture. Yaw 90 looks toward the patient's left (+L), pitch 90 toward anterior,
// yaw 180 toward the head. Yaw and roll are in (-180, 180], pitch in [-90, 90]; within 2e-4
// degrees of pitch +-90 (looking straight anterior or posterior) yaw and roll turn about the same
// axis, and roll is taken as 0.
#ifndef lumenCameraReadout_h
#define lumenCameraReadout_h

#include "lumenWalkThrough.h"

#include <Eigen/Core>

#include <string>

namespace lumen
{
namespace rendering
{

class WallCollision;

struct CameraReadout
{
  Eigen::Vector3d Position = Eigen::Vector3d::Zero(); ///< mm, LPS
  double Yaw = 0.0;                                   ///< degrees, see the file's comment
  double Pitch = 0.0;
  double Roll = 0.0;
  double ArcLength = -1;    ///< mm along the path of the nearest path point; -1 without a path
  double Fraction = -1;     ///< that arc length over the path's length; -1 without a path
  double WallDistance = -1; ///< mm from the camera to the nearest wall; -1 without collision
  double LocalRadius = -1;  ///< mm, WallCollision::LocalRadius; -1 without collision
};

/// The reference orientation of the angles (looking toward the feet, anterior up).
Eigen::Quaterniond ReadoutReferenceOrientation();

/// The orientation of yaw, pitch and roll (degrees) from the reference: the inverse of the
/// angles ComputeReadout gives.
Eigen::Quaterniond OrientationFromReadoutAngles(double yaw, double pitch, double roll);

/// The readout of `pose`; `collision` and `walk` may be null (their fields are then -1).
CameraReadout ComputeReadout(
  const CameraPose& pose, const WallCollision* collision, const WalkThrough* walk);

/// One line, the parts that are known (no path: no arc; no collision: no wall and radius; fps
/// < 0: no rate): "Position <12.3, -45.6, 78.9> mm LPS · yaw 12° pitch -3° roll 0° · arc 123.4
/// mm (45 %) · wall 3.2 mm · radius 8.1 mm · 30 fps" (UTF-8).
std::string FormatReadout(const CameraReadout& readout, double fps = -1);

} // namespace rendering
} // namespace lumen

#endif
