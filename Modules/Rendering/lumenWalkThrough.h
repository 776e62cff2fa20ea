// The automated walk-through (report, section "automated path", step 4): the camera rides the
// B-spline path (vtkLumenBSplinePath's output) on its rotation-minimising frames, so it does not
// spin about the tangent: at arc length s it sits on the path (linear between samples), looks
// along the Tangent and has the frame's Normal as view-up; between samples the frame is slerped.
// Playback is deterministic: no clock inside, the caller advances it by elapsed seconds.
//
// Keyframes turn the camera away from the frame at chosen arc lengths, either by yaw / pitch /
// roll relative to the frame (degrees; yaw turns left about the view-up, pitch looks up, roll
// turns clockwise as the viewer sees it, as in vtkLumenEndoscopeStyle) or toward a point. The
// offset rotation from the frame is slerped between two keyframes, with the parameter eased by
// 3t^2 - 2t^3 so the camera starts and stops turning smoothly (the midpoint is still the slerp
// midpoint), and held before the first and after the last. They are saved beside the path as
// path-keyframes.json:
//   { "keyframes": [ { "arc_length": 20, "yaw": 30, "pitch": 0, "roll": 0 },
//                    { "arc_length": 60, "look_at": [ x, y, z ] } ] }
// read strictly: an unknown key or a bad value is a lumen::ParameterError naming the key
// ("keyframes[1].look_at").
#ifndef lumenWalkThrough_h
#define lumenWalkThrough_h

#include "lumenJson.h"

#include <Eigen/Geometry>

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

class vtkCamera;
class vtkPolyData;

namespace lumen
{
namespace rendering
{

/// A camera position and orientation. The orientation maps the camera's own axes (x forward,
/// y up, z right) to world directions.
struct CameraPose
{
  Eigen::Vector3d Position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond Orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d Direction() const { return this->Orientation * Eigen::Vector3d::UnitX(); }
  Eigen::Vector3d Up() const { return this->Orientation * Eigen::Vector3d::UnitY(); }
};

/// Sets the camera's position, focal point (focalDistance mm ahead) and view-up from the pose.
void ApplyPose(const CameraPose& pose, vtkCamera* camera, double focalDistance = 10.0);
/// The pose of a camera: at its position, looking at its focal point, its view-up made
/// orthogonal to the view direction.
CameraPose PoseFromCamera(vtkCamera* camera);

struct Keyframe
{
  double ArcLength = 0.0;                      ///< mm along the path, [0, path length]
  std::optional<std::array<double, 3>> LookAt; ///< look toward this point (mm), or
  double Yaw = 0.0;                            ///< degrees relative to the frame, [-180, 180]
  double Pitch = 0.0;                          ///< degrees, [-180, 180]
  double Roll = 0.0;                           ///< degrees, [-180, 180]
};

/// The file the keyframes of `pathFile` are kept in: path-keyframes.json in its folder.
std::filesystem::path KeyframesFileFor(const std::filesystem::path& pathFile);

class WalkThrough
{
public:
  /// `path`: a polyline with point data Tangent and normals (the "Normal"/"Normals" array or
  /// the point data's normals), and ArcLength (else the chord length is used). Throws
  /// lumen::Error for a path with fewer than two points or without the frame arrays.
  explicit WalkThrough(vtkPolyData* path);

  double GetLength() const { return this->ArcLengths.back(); }
  int GetNumberOfSamples() const { return static_cast<int>(this->Positions.size()); }
  double GetSampleArcLength(int i) const { return this->ArcLengths[static_cast<size_t>(i)]; }

  ///@{
  /// Where the camera is. Clamped to [0, GetLength()] and [0, 1].
  void SetArcLength(double s);
  double GetArcLength() const { return this->ArcLength; }
  void SetFraction(double fraction);
  double GetFraction() const { return this->ArcLength / this->GetLength(); }
  ///@}

  ///@{
  /// Playback. Speed in mm/s, >= 0 (default 10). Reverse: the camera moves toward the start and
  /// looks that way.
  void Play() { this->Playing = true; }
  void Pause() { this->Playing = false; }
  bool IsPlaying() const { return this->Playing; }
  void SetSpeed(double mmPerSecond);
  double GetSpeed() const { return this->Speed; }
  void SetReverse(bool reverse) { this->Reverse = reverse; }
  bool GetReverse() const { return this->Reverse; }
  ///@}

  /// While playing, moves Speed * seconds along the path (backwards when reversed); stops and
  /// pauses at the ends. Returns the new arc length.
  double Advance(double seconds);

  /// The path's own frame at s (looking along the Tangent, or against it when reversed), without
  /// keyframes.
  CameraPose GetFramePose(double s) const;
  /// The camera at s with the keyframes' offsets.
  CameraPose GetPose(double s) const;
  CameraPose GetPose() const { return this->GetPose(this->ArcLength); }
  void ApplyTo(vtkCamera* camera, double focalDistance = 10.0) const;

  /// The arc length (mm) of the point on the path (the polyline through the samples) nearest
  /// to `x`: where a camera that left the path, or a point picked on a slice, is along it.
  double NearestArcLength(const Eigen::Vector3d& x) const;

  ///@{
  /// Keyframes, in increasing arc length. Throws lumen::ParameterError naming
  /// "keyframes[i].<key>" for one out of range or out of order.
  void SetKeyframes(const std::vector<Keyframe>& keyframes);
  const std::vector<Keyframe>& GetKeyframes() const { return this->Keyframes; }
  ///@}

  Json KeyframesToJson() const;
  /// Strict: see the file's comment. Ranges that need the path are checked by SetKeyframes.
  static std::vector<Keyframe> KeyframesFromJson(const Json& json);
  void SaveKeyframes(const std::filesystem::path& file) const;
  /// Reads and sets the keyframes; a ParameterError keeps its key and names the file.
  void LoadKeyframes(const std::filesystem::path& file);

private:
  /// The frame (x along the tangent, y the normal) at s, slerped between samples.
  Eigen::Quaterniond FrameAt(double s, Eigen::Vector3d& position) const;
  /// The keyframes' offset from the frame at s, for the current direction.
  Eigen::Quaterniond OffsetAt(double s) const;

  std::vector<Eigen::Vector3d> Positions;
  std::vector<Eigen::Quaterniond> Frames;
  std::vector<double> ArcLengths;
  double ArcLength = 0.0;
  double Speed = 10.0;
  bool Playing = false;
  bool Reverse = false;
  std::vector<Keyframe> Keyframes;
  std::vector<Eigen::Quaterniond> Offsets[2]; ///< per keyframe, forward and reversed
};

} // namespace rendering
} // namespace lumen

#endif
