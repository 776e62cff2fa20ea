// The walk-through on a helix tube's path (lumen::path::ComputePath): the camera's frames are
// the path's rotation-minimising frames at the samples, playback moves speed x time, reverse
// looks back, scrubbing clamps; keyframes: exact at a keyframe, the slerp midpoint halfway,
// held outside, a JSON round trip, and strict reading that names the bad key.
#include "lumenError.h"
#include "lumenPath.h"
#include "lumenTestSupport.h"
#include "lumenTubeMesh.h"
#include "lumenWalkThrough.h"

#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cmath>
#include <fstream>

using lumen::rendering::CameraPose;
using lumen::rendering::Keyframe;
using lumen::rendering::WalkThrough;

namespace
{

constexpr double Pi = 3.14159265358979323846;

vtkSmartPointer<vtkPolyData> HelixPath()
{
  static vtkSmartPointer<vtkPolyData> path;
  if (!path)
  {
    auto helix = lumen::test::Helix(25.0, 6.0);
    auto tube = lumen::test::MakeTube(helix, 0.0, 4 * Pi, 800, 40, 5.0);
    lumen::path::PathParameters parameters;
    parameters.Start = { helix(0.1).x(), helix(0.1).y(), helix(0.1).z() };
    parameters.End = { helix(4 * Pi - 0.1).x(), helix(4 * Pi - 0.1).y(), helix(4 * Pi - 0.1).z() };
    parameters.PlaneSpacing = 1.5;
    path = lumen::path::ComputePath(tube, parameters).Path;
  }
  return path;
}

Eigen::Vector3d Tuple(vtkDataArray* array, vtkIdType i)
{
  Eigen::Vector3d v;
  array->GetTuple(i, v.data());
  return v;
}

double Angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b)
{
  return a.angularDistance(b);
}

Eigen::Quaterniond YawPitchRoll(double yaw, double pitch, double roll)
{
  const double r = Pi / 180.0;
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw * r, Eigen::Vector3d::UnitY()) *
    Eigen::AngleAxisd(pitch * r, Eigen::Vector3d::UnitZ()) *
    Eigen::AngleAxisd(roll * r, Eigen::Vector3d::UnitX()));
}

std::string ParameterOfLoad(WalkThrough& walk, const std::filesystem::path& file,
  const std::string& text, std::string* message = nullptr)
{
  std::ofstream(file) << text;
  try
  {
    walk.LoadKeyframes(file);
  }
  catch (const lumen::ParameterError& e)
  {
    if (message)
    {
      *message = e.what();
    }
    return e.GetParameter();
  }
  return "(no error)";
}

} // namespace

TEST(WalkThrough, FramesAreThePathsRotationMinimisingFramesAtTheSamples)
{
  vtkPolyData* path = HelixPath();
  WalkThrough walk(path);
  vtkDataArray* arc = path->GetPointData()->GetArray("ArcLength");
  vtkDataArray* tangent = path->GetPointData()->GetArray("Tangent");
  vtkDataArray* normal = path->GetPointData()->GetNormals();
  ASSERT_GT(path->GetNumberOfPoints(), 100);
  double worst = 0.0;
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
  {
    const CameraPose pose = walk.GetPose(arc->GetComponent(i, 0));
    Eigen::Vector3d p;
    path->GetPoint(i, p.data());
    worst = std::max({ worst, (pose.Position - p).norm(),
      (pose.Direction() - Tuple(tangent, i)).norm(), (pose.Up() - Tuple(normal, i)).norm() });
  }
  EXPECT_LT(worst, 1e-6);
  // Between samples the up stays across the view direction (no spin, no tilt).
  const CameraPose mid = walk.GetPose(0.5 * (arc->GetComponent(10, 0) + arc->GetComponent(11, 0)));
  EXPECT_NEAR(mid.Up().dot(mid.Direction()), 0.0, 1e-12);
  EXPECT_GT(mid.Up().dot(Tuple(normal, 10)), 0.99);
}

TEST(WalkThrough, AdvanceReverseAndScrub)
{
  WalkThrough walk(HelixPath());
  const double length = walk.GetLength();
  ASSERT_GT(length, 100.0);
  walk.SetSpeed(12.0);
  walk.Advance(1.0);
  EXPECT_DOUBLE_EQ(walk.GetArcLength(), 0.0); // paused: no move
  walk.Play();
  walk.Advance(0.5);
  EXPECT_NEAR(walk.GetArcLength(), 6.0, 1e-12);
  walk.Advance(0.25);
  EXPECT_NEAR(walk.GetArcLength(), 9.0, 1e-12);
  walk.SetReverse(true);
  walk.Advance(0.5);
  EXPECT_NEAR(walk.GetArcLength(), 3.0, 1e-12);
  // Reversed, the camera looks back along the path with the same up.
  const CameraPose forward = [&]
  {
    walk.SetReverse(false);
    return walk.GetPose();
  }();
  walk.SetReverse(true);
  const CameraPose back = walk.GetPose();
  EXPECT_LT((back.Direction() + forward.Direction()).norm(), 1e-12);
  EXPECT_LT((back.Up() - forward.Up()).norm(), 1e-12);
  EXPECT_LT((back.Position - forward.Position).norm(), 1e-12);
  walk.Advance(10.0); // past the start: stops there and pauses
  EXPECT_DOUBLE_EQ(walk.GetArcLength(), 0.0);
  EXPECT_FALSE(walk.IsPlaying());
  walk.SetArcLength(-5.0);
  EXPECT_DOUBLE_EQ(walk.GetArcLength(), 0.0);
  walk.SetArcLength(length + 100.0);
  EXPECT_DOUBLE_EQ(walk.GetArcLength(), length);
  walk.SetFraction(0.5);
  EXPECT_DOUBLE_EQ(walk.GetArcLength(), 0.5 * length);
  walk.SetFraction(2.0);
  EXPECT_DOUBLE_EQ(walk.GetFraction(), 1.0);
  EXPECT_THROW(walk.SetSpeed(-1.0), lumen::ParameterError);
  // The camera takes the pose.
  walk.SetReverse(false);
  walk.SetArcLength(20.0);
  vtkNew<vtkCamera> camera;
  walk.ApplyTo(camera, 5.0);
  const CameraPose pose = walk.GetPose();
  Eigen::Vector3d position, focal, up;
  camera->GetPosition(position.data());
  camera->GetFocalPoint(focal.data());
  camera->GetViewUp(up.data());
  EXPECT_LT((position - pose.Position).norm(), 1e-12);
  EXPECT_LT((focal - pose.Position - 5.0 * pose.Direction()).norm(), 1e-12);
  EXPECT_LT((up - pose.Up()).norm(), 1e-12);
}

TEST(WalkThrough, NearestArcLengthIsWhereAPointIsAlongThePath)
{
  WalkThrough walk(HelixPath());
  const double length = walk.GetLength();
  for (double s : { 3.0, 47.3, 0.5 * length, length - 2.0 })
  {
    const CameraPose pose = walk.GetFramePose(s);
    EXPECT_NEAR(walk.NearestArcLength(pose.Position), s, 1e-9);
    // 2 mm across the path (its radius of curvature is about 26 mm): the same place along it.
    // Between samples the slerped up is not quite across the chord: 0.1 mm of slack.
    EXPECT_NEAR(walk.NearestArcLength(pose.Position + 2.0 * pose.Up()), s, 0.1) << s;
    EXPECT_NEAR(walk.NearestArcLength(pose.Position - 2.0 * pose.Up()), s, 0.1) << s;
  }
  // Beyond the ends: the ends.
  const CameraPose first = walk.GetFramePose(0.0);
  const CameraPose last = walk.GetFramePose(length);
  EXPECT_DOUBLE_EQ(walk.NearestArcLength(first.Position - 10.0 * first.Direction()), 0.0);
  EXPECT_DOUBLE_EQ(walk.NearestArcLength(last.Position + 10.0 * last.Direction()), length);
}

TEST(WalkThrough, KeyframesAreExactAtTheKeyframeAndSlerpedBetween)
{
  WalkThrough walk(HelixPath());
  const double s1 = 30.0;
  const double s2 = 70.0;
  walk.SetKeyframes(
    { { s1, std::nullopt, 30.0, 0.0, 0.0 }, { s2, std::nullopt, 0.0, 20.0, 10.0 } });
  const Eigen::Quaterniond q1 = YawPitchRoll(30.0, 0.0, 0.0);
  const Eigen::Quaterniond q2 = YawPitchRoll(0.0, 20.0, 10.0);
  for (const bool reverse : { false, true })
  {
    walk.SetReverse(reverse);
    const auto expect = [&](double s, const Eigen::Quaterniond& offset)
    { return Angle(walk.GetPose(s).Orientation, walk.GetFramePose(s).Orientation * offset); };
    EXPECT_LT(expect(s1, q1), 1e-9);
    EXPECT_LT(expect(s2, q2), 1e-9);
    EXPECT_LT(expect(0.5 * (s1 + s2), q1.slerp(0.5, q2)), 1e-9);
    EXPECT_LT(expect(5.0, q1), 1e-9);   // held before the first
    EXPECT_LT(expect(100.0, q2), 1e-9); // and after the last
  }
  // Yaw 30 turns left: forward becomes cos 30 tangent - sin 30 binormal (the right axis).
  walk.SetReverse(false);
  const CameraPose frame = walk.GetFramePose(s1);
  const Eigen::Vector3d right = frame.Direction().cross(frame.Up());
  EXPECT_LT((walk.GetPose(s1).Direction() -
              (std::cos(Pi / 6) * frame.Direction() - std::sin(Pi / 6) * right))
              .norm(),
    1e-9);
  // A look-at keyframe looks at its point.
  const Eigen::Vector3d target = walk.GetFramePose(50.0).Position + Eigen::Vector3d(3, -4, 12);
  walk.SetKeyframes({ { 50.0, std::array<double, 3>{ target.x(), target.y(), target.z() } } });
  const CameraPose look = walk.GetPose(50.0);
  EXPECT_LT((look.Direction() - (target - look.Position).normalized()).norm(), 1e-9);
  walk.SetReverse(true);
  EXPECT_LT((walk.GetPose(50.0).Direction() - (target - look.Position).normalized()).norm(), 1e-9);
  // Out of range or order: named.
  try
  {
    walk.SetKeyframes({ { 10.0, std::nullopt }, { 5.0, std::nullopt } });
    FAIL() << "no error for keyframes out of order";
  }
  catch (const lumen::ParameterError& e)
  {
    EXPECT_EQ(e.GetParameter(), "keyframes[1].arc_length");
  }
}

TEST(WalkThrough, KeyframesJsonRoundTripAndStrictReading)
{
  lumen::test::ScratchFolder folder;
  EXPECT_EQ(lumen::rendering::KeyframesFileFor("/data/run/path.vtp"),
    std::filesystem::path("/data/run/path-keyframes.json"));
  WalkThrough walk(HelixPath());
  walk.SetKeyframes({ { 12.5, std::nullopt, -15.0, 5.0, 2.5 },
    { 40.0, std::array<double, 3>{ 1.0, 2.0, 3.0 } }, { 80.0, std::nullopt, 0.0, 0.0, 45.0 } });
  const auto file = lumen::rendering::KeyframesFileFor(folder / "path.vtp");
  walk.SaveKeyframes(file);
  WalkThrough loaded(HelixPath());
  loaded.LoadKeyframes(file);
  ASSERT_EQ(loaded.GetKeyframes().size(), 3u);
  EXPECT_EQ(loaded.KeyframesToJson(), walk.KeyframesToJson());
  for (double s = 0.0; s < walk.GetLength(); s += 7.3)
  {
    EXPECT_LT(Angle(loaded.GetPose(s).Orientation, walk.GetPose(s).Orientation), 1e-12);
  }

  const auto bad = folder / "bad.json";
  std::string message;
  EXPECT_EQ(ParameterOfLoad(walk, bad,
              R"({"keyframes": [{"arc_length": 1}, {"arc_length": 2, "speed": 3}]})", &message),
    "keyframes[1].speed");
  EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
  EXPECT_EQ(ParameterOfLoad(walk, bad, R"({"keyframes": [{"arc_length": "ten"}]})"),
    "keyframes[0].arc_length");
  EXPECT_EQ(
    ParameterOfLoad(walk, bad, R"({"keyframes": [{"yaw": 3}]})"), "keyframes[0].arc_length");
  EXPECT_EQ(ParameterOfLoad(walk, bad, R"({"keyframes": [{"arc_length": 1, "yaw": 500}]})"),
    "keyframes[0].yaw");
  EXPECT_EQ(ParameterOfLoad(walk, bad, R"({"keyframes": [{"arc_length": 1e6}]})"),
    "keyframes[0].arc_length");
  EXPECT_EQ(ParameterOfLoad(walk, bad, R"({"keyframes": [{"arc_length": 1, "look_at": [1, 2]}]})"),
    "keyframes[0].look_at");
  EXPECT_EQ(ParameterOfLoad(
              walk, bad, R"({"keyframes": [{"arc_length": 1, "look_at": [1, 2, 3], "roll": 4}]})"),
    "keyframes[0].look_at");
  EXPECT_EQ(ParameterOfLoad(walk, bad, R"({"keyframes": [], "version": 2})"), "version");
  EXPECT_EQ(ParameterOfLoad(walk, bad, R"({"frames": []})"), "frames");
  // A failed load keeps the keyframes it had.
  EXPECT_EQ(walk.GetKeyframes().size(), 3u);
  EXPECT_THROW(WalkThrough(vtkNew<vtkPolyData>()), lumen::Error);
}
