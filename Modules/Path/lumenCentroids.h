// The slice-centroid families of vtkLumenSliceCentroids, as free functions over a
// MeshSliceIndex (report, section "automated path").
// - Axis: the report's method. Parallel planes along the mesh's principal axis; each
//   centroid is the average of all the plane's cut points, however many times it cuts the
//   lumen. Kept for comparison: it leaves the lumen where one plane cuts it twice (the stomach).
// - Adaptive: marching from one end through a point one step ahead of the last centroid (the
//   spacing, or a fifth of the local radius where that is more), each plane re-oriented (within
//   20 degrees of the running direction) perpendicular to the wall it cuts: the smallest
//   eigenvector of the cut triangles' normal tensor, a tube's or a funnel's axis. The loop that
//   contains that point (else the nearest) gives the next centroid, its area-weighted polygon
//   centroid; a loop far smaller than the last (a plane grazing the wall) makes the step back off,
//   and a loop more than twice as wide whose centroid jumps sideways (a cavity opening beside the
//   lumen, the fundus at the end of the oesophagus) is marched through but left out.
//   The running direction (damped: it turns at most step / radius per plane) follows the plane
//   normals and the chord over about one radius of arc; centroids never go back along it. Planes
//   are cut only near the previous cross-section, so each costs about the triangles it crosses.
#ifndef lumenCentroids_h
#define lumenCentroids_h

#include "lumenSlicing.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lumen
{
namespace path
{

struct SliceCentroid
{
  Eigen::Vector3d Point = Eigen::Vector3d::Zero();
  Eigen::Vector3d Normal = Eigen::Vector3d::UnitZ();
  double Area = 0.0;
  double Perimeter = 0.0;
  /// sqrt(Area / pi)
  double EquivalentRadius = 0.0;
  /// Largest distance from the centroid to its loop (mm).
  double Extent = 0.0;
  /// Adaptive: a centroid the march went on from but left out of its result (a plane that took
  /// in a cavity opening beside the lumen, see AdaptiveCentroids).
  bool OffLine = false;
};

struct CentroidOptions
{
  std::optional<Eigen::Vector3d> Start;
  std::optional<Eigen::Vector3d> End;
  double Spacing = 2.0;   ///< mm between planes
  int NumberOfPlanes = 0; ///< axis mode: planes (0: from Spacing)
  int MaximumNumberOfPlanes = 10000;
};

struct CentroidReport
{
  std::vector<std::string> Warnings;
  int Planes = 0;          ///< planes cut
  int SkippedPlanes = 0;   ///< planes that gave no usable loop
  bool ReachedEnd = false; ///< adaptive with an end point: the march got there
  int OffLinePlanes = 0;   ///< adaptive: centroids left out, off the lumen's line
  int TracedPlanes = 0;    ///< adaptive: planes whose contour was traced (the rest were cut)
};

// Progress: the functions below report through a lumen::Progress, at least once per plane (or
// every 2^16 vertices), so a cancelled one throws CancelledError within milliseconds.

/// The two surface vertices farthest apart along the mesh's edges (a double Dijkstra sweep),
/// and how many vertices the sweep did not reach (other components).
std::pair<int, int> FarthestVerticesAlongSurface(const std::vector<double>& points,
  const std::vector<std::array<int, 3>>& triangles, double& geodesicLength, size_t& unreached,
  const Progress& progress = {});

/// Inside test on a closed mesh: the point lies inside an odd number of closed loops of a plane
/// through it (tried with three orthogonal planes; open loops are ignored).
bool IsInsideMesh(const MeshSliceIndex& index, const Eigen::Vector3d& point);

std::vector<SliceCentroid> AxisCentroids(const MeshSliceIndex& index,
  const CentroidOptions& options, CentroidReport& report, const Progress& progress = {});

/// Adaptive centroids from `start` along `direction` (unit). With `startIsCentroid` the start
/// point is the first centroid (a given seed). Otherwise (a surface vertex) the march steps in
/// until a plane's closed loop contains its point, goes on a few radii until its planes are
/// perpendicular to the lumen, then marches back to where the lumen ends and starts there. Stops at
/// options.End (appended as the last centroid), where the lumen ends, or after
/// MaximumNumberOfPlanes.
std::vector<SliceCentroid> AdaptiveCentroids(const MeshSliceIndex& index,
  const Eigen::Vector3d& start, const Eigen::Vector3d& direction, bool startIsCentroid,
  const CentroidOptions& options, CentroidReport& report, const Progress& progress = {});

/// The lumen's direction at a point inside it: the normal of the plane through the point whose
/// cross-section (the closed loop around the point) has the smallest area, searched over a
/// hemisphere of directions and refined. Oriented towards `towards` when given, else towards
/// the mesh's vertex centroid (away from the nearer end). Returns false when no plane through
/// the point has a closed loop around it.
bool InitialDirection(const MeshSliceIndex& index, const Eigen::Vector3d& at,
  const std::optional<Eigen::Vector3d>& towards, Eigen::Vector3d& direction,
  const Progress& progress = {});

/// Distance from a point to the nearest mesh vertex (a cheap local radius for dense meshes).
double NearestVertexDistance(const std::vector<double>& points, const Eigen::Vector3d& at);

} // namespace path
} // namespace lumen

#endif
