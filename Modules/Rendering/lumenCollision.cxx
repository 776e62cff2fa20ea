#include "lumenCollision.h"

#include "lumenError.h"

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumen
{
namespace rendering
{

namespace
{

// Distances below this (mm) count as reached: the pushes are exact on flat wall, the rest is
// rounding.
constexpr double Tolerance = 1e-9;

void CheckRange(const char* key, double value, double low, double high)
{
  if (!(value >= low && value <= high))
  {
    throw ParameterError(key,
      "must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " +
        std::to_string(value));
  }
}

/// The unit direction from the wall point toward x (into the lumen when x is inside); the
/// inward triangle normal when x is on the wall.
Eigen::Vector3d AwayFromWall(const Eigen::Vector3d& x, const WallPoint& wall)
{
  const Eigen::Vector3d d = x - wall.Point;
  const double length = d.norm();
  return length > Tolerance ? Eigen::Vector3d(d / length) : Eigen::Vector3d(-wall.Normal);
}

} // namespace

void CollisionParameters::Validate() const
{
  CheckRange("maximum_clearance", this->MaximumClearance, 0.0, 100.0);
  CheckRange("clearance_ratio", this->ClearanceRatio, 0.0, 1.0);
  CheckRange("maximum_iterations", this->MaximumIterations, 1, 100);
  CheckRange("maximum_substeps", this->MaximumSubsteps, 1, 1e6);
  CheckRange("relative_tolerance", this->RelativeTolerance, 0.0, 0.1);
}

WallCollision::WallCollision(
  vtkPolyData* surface, vtkPolyData* path, const CollisionParameters& parameters)
  : Parameters((parameters.Validate(), parameters))
  , Locator(surface)
  , Surface(surface)
{
  if (path && path->GetNumberOfPoints() > 0 && path->GetPointData()->GetArray("Radius"))
  {
    this->Path = path;
    this->PathRadius = path->GetPointData()->GetArray("Radius");
    this->PathLocator = vtkSmartPointer<vtkStaticPointLocator>::New();
    this->PathLocator->SetDataSet(path);
    this->PathLocator->BuildLocator();
  }
}

WallCollision::~WallCollision() = default;

double WallCollision::LocalRadius(const Eigen::Vector3d& x) const
{
  return this->LocalRadius(x, this->PathLocator ? WallPoint() : this->Query(x));
}

double WallCollision::LocalRadius(const Eigen::Vector3d& x, const WallPoint& wall) const
{
  if (this->PathLocator)
  {
    const vtkIdType nearest = this->PathLocator->FindClosestPoint(x.data());
    return this->PathRadius->GetComponent(nearest, 0);
  }
  const Eigen::Vector3d away = AwayFromWall(x, wall);
  // The opposite wall: the first hit from x along the away direction. A surface that is open
  // that way gives no hit; then x is taken to be on the lumen's axis.
  double t = 0.0;
  if (this->Locator.IntersectSegment(x, away, 1e6, t))
  {
    return 0.5 * (wall.Distance + t);
  }
  return wall.Distance;
}

double WallCollision::RequiredClearance(const Eigen::Vector3d& x) const
{
  return std::min(
    this->Parameters.MaximumClearance, this->Parameters.ClearanceRatio * this->LocalRadius(x));
}

bool WallCollision::PushOut(
  Eigen::Vector3d& x, double clearance, Eigen::Vector3d& remaining, WallPoint& wall) const
{
  bool pushed = false;
  for (int i = 0; i < this->Parameters.MaximumIterations; ++i)
  {
    wall = this->Query(x);
    if (wall.Distance >= clearance - Tolerance)
    {
      return pushed;
    }
    pushed = true;
    const Eigen::Vector3d away = AwayFromWall(x, wall);
    // No further than 0.9 of the wall-free ball, so a push can't cross another wall either.
    x += std::min(clearance - wall.Distance, 0.9 * wall.Distance) * away;
    const double into = remaining.dot(away);
    if (into < 0.0)
    {
      remaining -= into * away;
    }
  }
  wall = this->Query(x); // x moved after the last query
  return pushed;
}

MoveResult WallCollision::Move(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const
{
  MoveResult result;
  // `wall` is always the wall point of the current x: each query serves the next step too.
  WallPoint wall = this->Query(from);
  result.Clearance = std::min(this->Parameters.MaximumClearance,
    this->Parameters.ClearanceRatio * this->LocalRadius(from, wall));
  const double clearance = result.Clearance;
  Eigen::Vector3d x = from;
  Eigen::Vector3d remaining = to - from;
  for (int step = 0; step < this->Parameters.MaximumSubsteps; ++step)
  {
    const double length = remaining.norm();
    if (length <= Tolerance)
    {
      break;
    }
    // The open ball of radius free around x holds no wall (Query may overestimate a far wall's
    // distance by its tolerance), so a sub-step shorter than it cannot cross the wall; 0.4 of it
    // leaves room to push back out to the clearance.
    const double free = wall.Distance / (1.0 + this->Parameters.RelativeTolerance);
    const double reach = std::max(free - clearance, 0.4 * free);
    if (reach <= Tolerance)
    {
      result.Collided = true; // on the wall: nowhere to go
      break;
    }
    const double s = std::min(length, reach);
    const Eigen::Vector3d delta = remaining * (s / length);
    x += delta;
    remaining -= delta;
    result.Collided = this->PushOut(x, clearance, remaining, wall) || result.Collided;
  }
  result.Position = x;
  result.Wall = wall;
  return result;
}

} // namespace rendering
} // namespace lumen
