// The endoscope's collision with the lumen wall: the camera keeps a minimum clearance from the
// wall and slides along it when pushed into it, so it never passes through. Built once per
// surface on lumen::rendering::WallLocator; the local lumen radius, which sets the clearance,
// comes from the path's "Radius" array at the nearest path sample, or, without a path, from the
// chord through the camera along the wall normal.
#ifndef lumenCollision_h
#define lumenCollision_h

#include "lumenWallLocator.h"

#include <vtkSmartPointer.h>

#include <memory>

class vtkDataArray;
class vtkPolyData;
class vtkStaticPointLocator;

namespace lumen
{
namespace rendering
{

struct CollisionParameters
{
  double MaximumClearance = 2.0; ///< mm: the clearance is never more than this, [0, 100]
  double ClearanceRatio = 0.2;   ///< of the local lumen radius, [0, 1]
  int MaximumIterations = 8;     ///< push-out rounds per sub-step, [1, 100]
  int MaximumSubsteps = 1000;    ///< sub-steps per move (a long move in a narrow lumen), [1, 1e6]
  /// How much a wall farther than MaximumClearance may be overestimated by Query, as a fraction
  /// of its distance, [0, 0.1]: such a distance only sets how long the next sub-step may be, so
  /// it need not be exact, and on a tube's axis an exact answer costs 20 times more. Nearer
  /// walls, where the clearance is decided, are always exact.
  double RelativeTolerance = 0.01;

  /// Throws lumen::ParameterError naming the member (snake case) and its range.
  void Validate() const;
};

/// What a move did.
struct MoveResult
{
  Eigen::Vector3d Position = Eigen::Vector3d::Zero(); ///< where the camera ends up
  bool Collided = false;                              ///< the wall stopped or deflected the move
  double Clearance = 0.0;                             ///< the clearance this move kept (mm)
  WallPoint Wall;                                     ///< the wall point nearest to Position
};

class WallCollision
{
public:
  /// `surface`: the closed lumen surface (mm). `path`, optional: the walk-through with its
  /// "Radius" point data. Throws lumen::Error for a surface without triangles and
  /// lumen::ParameterError for bad parameters.
  explicit WallCollision(
    vtkPolyData* surface, vtkPolyData* path = nullptr, const CollisionParameters& parameters = {});
  ~WallCollision();
  WallCollision(const WallCollision&) = delete;
  WallCollision& operator=(const WallCollision&) = delete;

  /// Distance to the wall, closest point and wall normal: exact when the wall is nearer than
  /// MaximumClearance, within RelativeTolerance of its distance beyond.
  WallPoint Query(const Eigen::Vector3d& x) const
  {
    return this->Locator.FindClosestPoint(
      x, this->Parameters.RelativeTolerance, this->Parameters.MaximumClearance);
  }
  /// True when x is inside the lumen: on the inner side of the nearest wall and at least
  /// `clearance` mm from it. The inner side comes from the surface's orientation, found once
  /// from the sign of its enclosed volume, so inward- and outward-wound surfaces both work.
  bool IsInside(const Eigen::Vector3d& x, double clearance = 0.0) const;

  /// The local lumen radius at x (mm): the path's Radius at the nearest path sample when the
  /// path has one, else half the chord through x along the direction away from the nearest wall.
  double LocalRadius(const Eigen::Vector3d& x) const;

  /// min(MaximumClearance, ClearanceRatio * LocalRadius(x)).
  double RequiredClearance(const Eigen::Vector3d& x) const;

  /// Moves from `from` toward `to` keeping RequiredClearance(from) from the wall. The move is cut
  /// into sub-steps no longer than the wall-free ball around the current point allows (so no
  /// sub-step can cross the wall, however long the move); after each, a point closer than the
  /// clearance is pushed out along the direction away from the nearest wall and the component of
  /// the rest of the move into that wall is removed, which makes the camera slide. The camera
  /// stays on the side of the wall it starts on.
  MoveResult Move(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  const CollisionParameters& GetParameters() const { return this->Parameters; }
  const WallLocator& GetLocator() const { return this->Locator; }

private:
  double LocalRadius(const Eigen::Vector3d& x, const WallPoint& wall) const;
  /// Pushes x out to `clearance` from the wall, removing the into-wall part of `remaining`;
  /// returns whether it had to. `wall` is left as the wall point of the final x.
  bool PushOut(
    Eigen::Vector3d& x, double clearance, Eigen::Vector3d& remaining, WallPoint& wall) const;

  CollisionParameters Parameters;
  WallLocator Locator;
  vtkSmartPointer<vtkPolyData> Surface;
  mutable int Winding = 0; ///< +1 outward normals, -1 inward, 0 not known yet
  vtkSmartPointer<vtkPolyData> Path;
  vtkSmartPointer<vtkStaticPointLocator> PathLocator;
  vtkDataArray* PathRadius = nullptr;
};

} // namespace rendering
} // namespace lumen

#endif
