#include "lumenWalkThrough.h"

#include "lumenError.h"

#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace lumen
{
namespace rendering
{

namespace
{

constexpr double DegreesToRadians = 3.14159265358979323846 / 180.0;

/// The rotation whose x, y and z axes are forward, up and forward x up (up is made orthogonal
/// to forward).
Eigen::Quaterniond Orientation(const Eigen::Vector3d& forward, const Eigen::Vector3d& up)
{
  const Eigen::Vector3d x = forward.normalized();
  Eigen::Vector3d y = up - up.dot(x) * x;
  if (y.norm() < 1e-12)
  {
    y = x.unitOrthogonal();
  }
  y.normalize();
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = y;
  m.col(2) = x.cross(y);
  return Eigen::Quaterniond(m).normalized();
}

/// Turned by 180 degrees about the up axis: looking back along the path.
Eigen::Quaterniond Reversed(const Eigen::Quaterniond& q)
{
  return q *
    Eigen::Quaterniond(Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitY()));
}

Eigen::Quaterniond YawPitchRoll(double yaw, double pitch, double roll)
{
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw * DegreesToRadians, Eigen::Vector3d::UnitY()) *
    Eigen::AngleAxisd(pitch * DegreesToRadians, Eigen::Vector3d::UnitZ()) *
    Eigen::AngleAxisd(roll * DegreesToRadians, Eigen::Vector3d::UnitX()));
}

vtkDataArray* NormalsOf(vtkPolyData* path)
{
  vtkPointData* data = path->GetPointData();
  if (vtkDataArray* normals = data->GetNormals())
  {
    return normals;
  }
  return data->GetArray("Normals") ? data->GetArray("Normals") : data->GetArray("Normal");
}

std::string KeyOf(size_t index, const char* key)
{
  return "keyframes[" + std::to_string(index) + "]." + key;
}

double NumberAt(const Json& object, const char* key, size_t index, double low, double high)
{
  const Json& value = object.at(key);
  if (!value.is_number())
  {
    throw ParameterError(KeyOf(index, key), "must be a number, got " + DescribeJson(value));
  }
  const double number = value.get<double>();
  if (!(number >= low && number <= high))
  {
    throw ParameterError(KeyOf(index, key),
      "must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " +
        DescribeJson(value));
  }
  return number;
}

Keyframe KeyframeFromJson(const Json& object, size_t index)
{
  if (!object.is_object())
  {
    throw ParameterError("keyframes[" + std::to_string(index) + "]", "must be a JSON object");
  }
  static const char* const known[] = { "arc_length", "look_at", "yaw", "pitch", "roll" };
  for (auto it = object.begin(); it != object.end(); ++it)
  {
    if (std::find(std::begin(known), std::end(known), it.key()) == std::end(known))
    {
      throw ParameterError(KeyOf(index, Excerpt(it.key(), 40).c_str()),
        "unknown key (known: arc_length, look_at, yaw, pitch, roll)");
    }
  }
  if (!object.contains("arc_length"))
  {
    throw ParameterError(KeyOf(index, "arc_length"), "is required");
  }
  Keyframe keyframe;
  keyframe.ArcLength = NumberAt(object, "arc_length", index, 0.0, 1e9);
  const double limit = 180.0;
  keyframe.Yaw = object.contains("yaw") ? NumberAt(object, "yaw", index, -limit, limit) : 0.0;
  keyframe.Pitch = object.contains("pitch") ? NumberAt(object, "pitch", index, -limit, limit) : 0.0;
  keyframe.Roll = object.contains("roll") ? NumberAt(object, "roll", index, -limit, limit) : 0.0;
  if (object.contains("look_at"))
  {
    const Json& value = object.at("look_at");
    if (!value.is_array() || value.size() != 3 ||
      !std::all_of(value.begin(), value.end(), [](const Json& v) { return v.is_number(); }))
    {
      throw ParameterError(
        KeyOf(index, "look_at"), "must be an array of three numbers, got " + DescribeJson(value));
    }
    if (object.contains("yaw") || object.contains("pitch") || object.contains("roll"))
    {
      throw ParameterError(KeyOf(index, "look_at"), "cannot be combined with yaw, pitch or roll");
    }
    keyframe.LookAt = std::array<double, 3>{ value[0].get<double>(), value[1].get<double>(),
      value[2].get<double>() };
  }
  return keyframe;
}

} // namespace

void ApplyPose(const CameraPose& pose, vtkCamera* camera, double focalDistance)
{
  const Eigen::Vector3d focal = pose.Position + focalDistance * pose.Direction();
  const Eigen::Vector3d up = pose.Up();
  camera->SetPosition(pose.Position.data());
  camera->SetFocalPoint(focal.data());
  camera->SetViewUp(up.data());
}

CameraPose PoseFromCamera(vtkCamera* camera)
{
  Eigen::Vector3d position, focal, up;
  camera->GetPosition(position.data());
  camera->GetFocalPoint(focal.data());
  camera->GetViewUp(up.data());
  const Eigen::Vector3d forward = (focal - position).normalized();
  const Eigen::Vector3d trueUp = (up - up.dot(forward) * forward).normalized();
  Eigen::Matrix3d axes;
  axes.col(0) = forward;
  axes.col(1) = trueUp;
  axes.col(2) = forward.cross(trueUp);
  CameraPose pose;
  pose.Position = position;
  pose.Orientation = Eigen::Quaterniond(axes).normalized();
  return pose;
}

std::filesystem::path KeyframesFileFor(const std::filesystem::path& pathFile)
{
  return pathFile.parent_path() / "path-keyframes.json";
}

WalkThrough::WalkThrough(vtkPolyData* path)
{
  if (!path || path->GetNumberOfPoints() < 2)
  {
    throw Error("walk-through: the path needs at least two points");
  }
  vtkDataArray* tangents = path->GetPointData()->GetArray("Tangent");
  vtkDataArray* normals = NormalsOf(path);
  if (!tangents || !normals || tangents->GetNumberOfComponents() != 3 ||
    normals->GetNumberOfComponents() != 3)
  {
    throw Error("walk-through: the path has no Tangent and Normal point data (write it with "
                "vtkLumenBSplinePath)");
  }
  vtkDataArray* arc = path->GetPointData()->GetArray("ArcLength");
  const vtkIdType n = path->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i)
  {
    Eigen::Vector3d p, t, normal;
    path->GetPoint(i, p.data());
    tangents->GetTuple(i, t.data());
    normals->GetTuple(i, normal.data());
    const double s = arc
      ? arc->GetComponent(i, 0)
      : (i == 0 ? 0.0 : this->ArcLengths.back() + (p - this->Positions.back()).norm());
    if (i > 0 && !(s > this->ArcLengths.back()))
    {
      continue; // a repeated sample: keep the first
    }
    this->Positions.push_back(p);
    this->Frames.push_back(Orientation(t, normal));
    this->ArcLengths.push_back(s);
  }
  if (this->Positions.size() < 2)
  {
    throw Error("walk-through: the path has zero length");
  }
  this->ArcLength = this->ArcLengths.front();
}

void WalkThrough::SetArcLength(double s)
{
  this->ArcLength = std::clamp(s, this->ArcLengths.front(), this->ArcLengths.back());
}

void WalkThrough::SetFraction(double fraction)
{
  this->SetArcLength(std::clamp(fraction, 0.0, 1.0) * this->GetLength());
}

void WalkThrough::SetSpeed(double mmPerSecond)
{
  if (!(mmPerSecond >= 0.0 && std::isfinite(mmPerSecond)))
  {
    throw ParameterError("speed", "must be a finite number >= 0");
  }
  this->Speed = mmPerSecond;
}

double WalkThrough::Advance(double seconds)
{
  if (!this->Playing || !(seconds > 0.0))
  {
    return this->ArcLength;
  }
  const double target = this->ArcLength + (this->Reverse ? -1.0 : 1.0) * this->Speed * seconds;
  this->SetArcLength(target);
  if (this->ArcLength != target)
  {
    this->Playing = false; // reached an end
  }
  return this->ArcLength;
}

Eigen::Quaterniond WalkThrough::FrameAt(double s, Eigen::Vector3d& position) const
{
  s = std::clamp(s, this->ArcLengths.front(), this->ArcLengths.back());
  const auto upper = std::upper_bound(this->ArcLengths.begin(), this->ArcLengths.end(), s);
  const size_t i =
    std::min(static_cast<size_t>(std::max<std::ptrdiff_t>(upper - this->ArcLengths.begin() - 1, 0)),
      this->ArcLengths.size() - 2);
  const double t = (s - this->ArcLengths[i]) / (this->ArcLengths[i + 1] - this->ArcLengths[i]);
  if (t <= 0.0)
  {
    position = this->Positions[i];
    return this->Frames[i];
  }
  if (t >= 1.0)
  {
    position = this->Positions[i + 1];
    return this->Frames[i + 1];
  }
  position = (1.0 - t) * this->Positions[i] + t * this->Positions[i + 1];
  return this->Frames[i].slerp(t, this->Frames[i + 1]);
}

CameraPose WalkThrough::GetFramePose(double s) const
{
  CameraPose pose;
  const Eigen::Quaterniond frame = this->FrameAt(s, pose.Position);
  pose.Orientation = this->Reverse ? Reversed(frame) : frame;
  return pose;
}

Eigen::Quaterniond WalkThrough::OffsetAt(double s) const
{
  const std::vector<Eigen::Quaterniond>& offsets = this->Offsets[this->Reverse ? 1 : 0];
  if (offsets.empty())
  {
    return Eigen::Quaterniond::Identity();
  }
  if (s <= this->Keyframes.front().ArcLength)
  {
    return offsets.front();
  }
  if (s >= this->Keyframes.back().ArcLength)
  {
    return offsets.back();
  }
  size_t k = 0;
  while (this->Keyframes[k + 1].ArcLength < s)
  {
    ++k;
  }
  const double t = (s - this->Keyframes[k].ArcLength) /
    (this->Keyframes[k + 1].ArcLength - this->Keyframes[k].ArcLength);
  return offsets[k].slerp(t * t * (3.0 - 2.0 * t), offsets[k + 1]);
}

CameraPose WalkThrough::GetPose(double s) const
{
  CameraPose pose = this->GetFramePose(s);
  pose.Orientation = (pose.Orientation * this->OffsetAt(s)).normalized();
  return pose;
}

void WalkThrough::ApplyTo(vtkCamera* camera, double focalDistance) const
{
  ApplyPose(this->GetPose(), camera, focalDistance);
}

double WalkThrough::NearestArcLength(const Eigen::Vector3d& x) const
{
  double nearest = std::numeric_limits<double>::infinity();
  double arcLength = this->ArcLengths.front();
  for (size_t i = 0; i + 1 < this->Positions.size(); ++i)
  {
    const Eigen::Vector3d& a = this->Positions[i];
    const Eigen::Vector3d ab = this->Positions[i + 1] - a;
    const double squared = ab.squaredNorm();
    const double t = squared > 0.0 ? std::clamp((x - a).dot(ab) / squared, 0.0, 1.0) : 0.0;
    const double distance = (a + t * ab - x).squaredNorm();
    if (distance < nearest)
    {
      nearest = distance;
      arcLength = this->ArcLengths[i] + t * (this->ArcLengths[i + 1] - this->ArcLengths[i]);
    }
  }
  return arcLength;
}

void WalkThrough::SetKeyframes(const std::vector<Keyframe>& keyframes)
{
  std::vector<Eigen::Quaterniond> offsets[2];
  for (size_t k = 0; k < keyframes.size(); ++k)
  {
    const Keyframe& key = keyframes[k];
    if (!(key.ArcLength >= 0.0 && key.ArcLength <= this->GetLength()))
    {
      throw ParameterError(KeyOf(k, "arc_length"),
        "must be in [0, " + std::to_string(this->GetLength()) + "] (the path's length), got " +
          std::to_string(key.ArcLength));
    }
    if (k > 0 && !(key.ArcLength > keyframes[k - 1].ArcLength))
    {
      throw ParameterError(KeyOf(k, "arc_length"), "must be greater than the previous keyframe's");
    }
    Eigen::Vector3d position;
    const Eigen::Quaterniond frame = this->FrameAt(key.ArcLength, position);
    for (int reverse = 0; reverse < 2; ++reverse)
    {
      const Eigen::Quaterniond base = reverse ? Reversed(frame) : frame;
      if (key.LookAt)
      {
        const Eigen::Vector3d toward = Eigen::Vector3d(key.LookAt->data()) - position;
        if (toward.norm() < 1e-9)
        {
          throw ParameterError(KeyOf(k, "look_at"), "is the camera's own position");
        }
        offsets[reverse].push_back(
          (base.conjugate() * Orientation(toward, base * Eigen::Vector3d::UnitY())).normalized());
      }
      else
      {
        offsets[reverse].push_back(YawPitchRoll(key.Yaw, key.Pitch, key.Roll));
      }
    }
  }
  this->Keyframes = keyframes;
  this->Offsets[0] = std::move(offsets[0]);
  this->Offsets[1] = std::move(offsets[1]);
}

Json WalkThrough::KeyframesToJson() const
{
  Json list = Json::array();
  for (const Keyframe& key : this->Keyframes)
  {
    Json item = { { "arc_length", key.ArcLength } };
    if (key.LookAt)
    {
      item["look_at"] = *key.LookAt;
    }
    else
    {
      item["yaw"] = key.Yaw;
      item["pitch"] = key.Pitch;
      item["roll"] = key.Roll;
    }
    list.push_back(item);
  }
  return Json{ { "keyframes", list } };
}

std::vector<Keyframe> WalkThrough::KeyframesFromJson(const Json& json)
{
  if (!json.is_object())
  {
    throw ParameterError("keyframes", "the file must hold a JSON object");
  }
  for (auto it = json.begin(); it != json.end(); ++it)
  {
    if (it.key() != "keyframes")
    {
      throw ParameterError(Excerpt(it.key(), 40), "unknown key (known: keyframes)");
    }
  }
  const auto list = json.find("keyframes");
  if (list == json.end() || !list->is_array())
  {
    throw ParameterError("keyframes", "must be an array");
  }
  std::vector<Keyframe> keyframes;
  for (size_t i = 0; i < list->size(); ++i)
  {
    keyframes.push_back(KeyframeFromJson((*list)[i], i));
  }
  return keyframes;
}

void WalkThrough::SaveKeyframes(const std::filesystem::path& file) const
{
  WriteJsonFile(file, this->KeyframesToJson());
}

void WalkThrough::LoadKeyframes(const std::filesystem::path& file)
{
  const Json json = ReadJsonFile(file);
  try
  {
    this->SetKeyframes(KeyframesFromJson(json));
  }
  catch (const ParameterError& e)
  {
    throw ParameterError(e.GetParameter(), e.GetReason() + " (in '" + file.string() + "')");
  }
}

} // namespace rendering
} // namespace lumen
