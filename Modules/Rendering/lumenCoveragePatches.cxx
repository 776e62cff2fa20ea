// The walk-through's poses, the unseen patches and the poses that visit them (lumenCoverage.h).
#include "lumenCoverage.h"

#include "lumenError.h"
#include "lumenParse.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace lumen
{
namespace rendering
{

namespace
{
using Vec3 = std::array<double, 3>;

double Distance2(const Vec3& a, const Vec3& b)
{
  return vtkMath::Distance2BetweenPoints(a.data(), b.data());
}

/// The path's point ids in walking order: its first polyline, or all points when it has none.
std::vector<vtkIdType> PathOrder(vtkPolyData* path)
{
  std::vector<vtkIdType> order;
  if (path->GetLines() && path->GetLines()->GetNumberOfCells() > 0)
  {
    vtkNew<vtkIdList> ids;
    path->GetLines()->GetCellAtId(0, ids);
    for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
    {
      order.push_back(ids->GetId(i));
    }
    return order;
  }
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
  {
    order.push_back(i);
  }
  return order;
}

/// A view-up perpendicular to `view`: `up` made perpendicular, or any perpendicular when it is
/// parallel.
Vec3 Orthogonal(const Vec3& view, const Vec3& up)
{
  Vec3 result = up;
  const double along = vtkMath::Dot(result.data(), view.data());
  for (int k = 0; k < 3; ++k)
  {
    result[k] -= along * view[k];
  }
  if (vtkMath::Normalize(result.data()) < 1e-6)
  {
    Vec3 v = view;
    Vec3 other;
    vtkMath::Perpendiculars(v.data(), result.data(), other.data(), 0.0);
  }
  return result;
}

ViewPose LookAt(const Vec3& position, const Vec3& target, const Vec3& up)
{
  ViewPose pose;
  pose.Position = position;
  pose.FocalPoint = target;
  Vec3 view{ target[0] - position[0], target[1] - position[1], target[2] - position[2] };
  vtkMath::Normalize(view.data());
  pose.ViewUp = Orthogonal(view, up);
  return pose;
}
} // namespace

std::vector<ViewPose> PathPoses(vtkPolyData* path, PathDirection direction)
{
  if (!path || path->GetNumberOfPoints() == 0)
  {
    throw Error("path: no points");
  }
  vtkDataArray* tangents = path->GetPointData()->GetArray("Tangent");
  if (!tangents || tangents->GetNumberOfComponents() != 3)
  {
    throw Error("path: no 'Tangent' point array of 3 components (expected a path written by "
                "lumen path)");
  }
  vtkDataArray* normals = path->GetPointData()->GetArray("Normal");
  if (!normals)
  {
    normals = path->GetPointData()->GetArray("Normals");
  }
  if (!normals)
  {
    normals = path->GetPointData()->GetNormals();
  }
  if (normals && normals->GetNumberOfComponents() != 3)
  {
    normals = nullptr;
  }
  const std::vector<vtkIdType> order = PathOrder(path);
  auto poses = [&](bool backward)
  {
    std::vector<ViewPose> result;
    for (size_t i = 0; i < order.size(); ++i)
    {
      const vtkIdType id = order[backward ? order.size() - 1 - i : i];
      Vec3 p;
      Vec3 t;
      Vec3 up{ 0.0, 0.0, 1.0 };
      path->GetPoint(id, p.data());
      tangents->GetTuple(id, t.data());
      if (normals)
      {
        normals->GetTuple(id, up.data());
      }
      if (vtkMath::Normalize(t.data()) <= 0.0)
      {
        throw Error("path: sample " + std::to_string(id) + " has a zero Tangent");
      }
      const double sign = backward ? -1.0 : 1.0;
      result.push_back(
        LookAt(p, { p[0] + sign * t[0], p[1] + sign * t[1], p[2] + sign * t[2] }, up));
    }
    return result;
  };
  std::vector<ViewPose> result;
  if (direction != PathDirection::Backward)
  {
    result = poses(false);
  }
  if (direction != PathDirection::Forward)
  {
    const std::vector<ViewPose> back = poses(true);
    result.insert(result.end(), back.begin(), back.end());
  }
  return result;
}

std::vector<UnseenPatch> FindUnseenPatches(
  Coverage& coverage, double minimumArea, const std::vector<unsigned char>& exclude)
{
  const std::vector<unsigned char>& seen = coverage.GetSeen();
  const std::vector<double>& areas = coverage.GetAreas();
  const auto& centroids = coverage.GetCentroids();
  const auto& normals = coverage.GetNormals();
  const vtkIdType n = static_cast<vtkIdType>(seen.size());
  std::vector<unsigned char> visited(n, 0);
  std::vector<UnseenPatch> patches;
  std::vector<vtkIdType> stack;
  for (vtkIdType start = 0; start < n; ++start)
  {
    const auto open = [&](vtkIdType c)
    { return !visited[c] && !seen[c] && areas[c] > 0.0 && (exclude.empty() || !exclude[c]); };
    if (!open(start))
    {
      continue;
    }
    UnseenPatch patch;
    visited[start] = 1;
    stack.assign(1, start);
    while (!stack.empty())
    {
      const vtkIdType c = stack.back();
      stack.pop_back();
      patch.Cells.push_back(c);
      patch.Area += areas[c];
      for (int k = 0; k < 3; ++k)
      {
        patch.Centroid[k] += areas[c] * centroids[c][k];
        patch.MeanNormal[k] += areas[c] * normals[c][k];
      }
      for (vtkIdType next : coverage.GetEdgeNeighbours(c))
      {
        if (open(next))
        {
          visited[next] = 1;
          stack.push_back(next);
        }
      }
    }
    if (patch.Area < minimumArea)
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      patch.Centroid[k] /= patch.Area;
    }
    vtkMath::Normalize(patch.MeanNormal.data());
    patches.push_back(std::move(patch));
  }
  std::sort(patches.begin(), patches.end(),
    [](const UnseenPatch& a, const UnseenPatch& b) { return a.Area > b.Area; });
  return patches;
}

namespace
{
/// The candidate poses of PoseForPatch (see lumenCoverage.h).
std::vector<ViewPose> PatchCandidates(
  Coverage& coverage, const UnseenPatch& patch, vtkPolyData* path)
{
  const auto& centroids = coverage.GetCentroids();
  const auto& normals = coverage.GetNormals();
  const double distance = coverage.GetParameters().ViewingDistance;
  vtkIdType anchor = patch.Cells.front();
  for (vtkIdType c : patch.Cells)
  {
    if (Distance2(centroids[c], patch.Centroid) < Distance2(centroids[anchor], patch.Centroid))
    {
      anchor = c;
    }
  }
  const Vec3& a = centroids[anchor];
  const Vec3& n = normals[anchor];
  std::vector<ViewPose> candidates;
  // Inward from the anchor, half-way to the wall opposite (within the viewing distance).
  const double start = 1e-3 * distance;
  const Vec3 from{ a[0] - start * n[0], a[1] - start * n[1], a[2] - start * n[2] };
  const Vec3 to{ a[0] - distance * n[0], a[1] - distance * n[1], a[2] - distance * n[2] };
  Vec3 hit = to;
  coverage.CastRay(from, to, &hit);
  const double free = std::sqrt(Distance2(a, hit));
  if (free > 2.0 * start)
  {
    const double t = 0.5 * free;
    const Vec3 p{ a[0] - t * n[0], a[1] - t * n[1], a[2] - t * n[2] };
    Vec3 up;
    Vec3 other;
    Vec3 v{ -n[0], -n[1], -n[2] };
    vtkMath::Perpendiculars(v.data(), up.data(), other.data(), 0.0);
    candidates.push_back(LookAt(p, a, up));
    if (Distance2(patch.Centroid, a) > 1e-12)
    {
      candidates.push_back(LookAt(p, patch.Centroid, up));
    }
  }
  // The path samples nearest to the anchor that see it directly.
  if (path && path->GetNumberOfPoints() > 0)
  {
    std::vector<std::pair<double, vtkIdType>> near;
    for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
    {
      Vec3 p;
      path->GetPoint(i, p.data());
      near.emplace_back(Distance2(p, a), i);
    }
    const size_t keep = std::min<size_t>(near.size(), 4);
    std::partial_sort(near.begin(), near.begin() + keep, near.end());
    for (size_t k = 0; k < keep && near[k].first <= distance * distance; ++k)
    {
      Vec3 p;
      path->GetPoint(near[k].second, p.data());
      candidates.push_back(LookAt(p, a, { 0.0, 0.0, 1.0 }));
    }
  }
  return candidates;
}
} // namespace

bool PoseForPatch(Coverage& coverage, const UnseenPatch& patch, vtkPolyData* path, ViewPose& pose)
{
  if (patch.Cells.empty())
  {
    return false;
  }
  const std::vector<double>& areas = coverage.GetAreas();
  std::vector<unsigned char> inPatch(areas.size(), 0);
  for (vtkIdType c : patch.Cells)
  {
    inPatch[c] = 1;
  }
  double best = 0.0;
  for (const ViewPose& candidate : PatchCandidates(coverage, patch, path))
  {
    double area = 0.0;
    for (vtkIdType c : coverage.VisibleUnseen(candidate))
    {
      area += inPatch[c] ? areas[c] : 0.0;
    }
    if (area > best)
    {
      best = area;
      pose = candidate;
    }
  }
  return best > 0.0;
}

void VisitParameters::Validate() const
{
  if (!(this->MinimumPatchArea >= 0.0) || !std::isfinite(this->MinimumPatchArea))
  {
    throw ParameterError(
      "minimum_patch_area", "must be >= 0 mm², got " + FormatNumber(this->MinimumPatchArea));
  }
  if (this->MaximumPoses < 0 || this->MaximumPoses > 100000)
  {
    throw ParameterError(
      "maximum_poses", "must be in [0, 100000], got " + std::to_string(this->MaximumPoses));
  }
}

VisitResult VisitUnseenPatches(Coverage& coverage, vtkPolyData* path,
  const VisitParameters& parameters, const Progress& progress)
{
  parameters.Validate();
  VisitResult result;
  std::vector<unsigned char> unreachable(coverage.GetSeen().size(), 0);
  while (static_cast<int>(result.Poses.size()) < parameters.MaximumPoses)
  {
    const std::vector<UnseenPatch> patches =
      FindUnseenPatches(coverage, std::max(parameters.MinimumPatchArea, 1e-300), unreachable);
    if (patches.empty())
    {
      break;
    }
    ViewPose pose;
    if (!PoseForPatch(coverage, patches.front(), path, pose))
    {
      ++result.PatchesUnreachable;
      for (vtkIdType c : patches.front().Cells)
      {
        unreachable[c] = 1;
      }
      continue;
    }
    coverage.Update(pose);
    result.Poses.push_back(pose);
    ++result.PatchesVisited;
    progress.Report(double(result.Poses.size()) / parameters.MaximumPoses);
  }
  return result;
}

} // namespace rendering
} // namespace lumen
