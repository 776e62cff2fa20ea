// The path through a branching lumen (issue 12): the route first (LumenRouteGraph), then the
// cutting planes along it, each perpendicular to the route and keeping the loop the route passes
// through, then the B-spline fit with the clearance check as for a single tube
// (vtkLumenBSplinePath). Where a plane still takes in more than the route's branch (a plane
// through a bifurcation cuts both children in one wide loop, or a loop's centroid lies off the
// route by more than half the local radius), the route's own point is the centroid there: the
// distance map's middle of the branch.
#ifndef lumenBranchPath_h
#define lumenBranchPath_h

#include "lumenCentroids.h"
#include "lumenRoute.h"
#include "lumenSlicing.h"

#include <Eigen/Core>

#include <vector>

namespace lumen
{
namespace path
{

/// Centroids along `route` (mm, in order) every `spacing` mm of arc: the first and last are the
/// route's ends. `report.OffLinePlanes` counts the planes whose centroid was the route's point.
std::vector<SliceCentroid> RouteCentroids(const MeshSliceIndex& index, const LumenRouteGraph& graph,
  const std::vector<Eigen::Vector3d>& route, double spacing, CentroidReport& report,
  const Progress& progress = {});

/// The point at arc length `s` of a polyline (clamped to its ends).
Eigen::Vector3d PointAtArc(
  const std::vector<Eigen::Vector3d>& line, const std::vector<double>& arcs, double s);

} // namespace path
} // namespace lumen

#endif
