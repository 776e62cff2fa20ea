#include "lumenBranchPath.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumen
{
namespace path
{

Eigen::Vector3d PointAtArc(
  const std::vector<Eigen::Vector3d>& line, const std::vector<double>& arcs, double s)
{
  if (s <= 0.0)
  {
    return line.front();
  }
  if (s >= arcs.back())
  {
    return line.back();
  }
  const size_t i =
    static_cast<size_t>(std::upper_bound(arcs.begin(), arcs.end(), s) - arcs.begin());
  const double length = arcs[i] - arcs[i - 1];
  const double t = length > 0.0 ? (s - arcs[i - 1]) / length : 0.0;
  return (1.0 - t) * line[i - 1] + t * line[i];
}

namespace
{
/// The closed loop of the cut that holds `point` (the smallest such loop), or null.
const ContourLoop* LoopAround(
  const PlaneCut& cut, const Eigen::Vector3d& normal, const Eigen::Vector3d& point)
{
  const ContourLoop* best = nullptr;
  for (const ContourLoop& loop : cut.Loops)
  {
    if (loop.Closed && LoopContains(loop.Points, normal, point) &&
      (!best || loop.Area < best->Area))
    {
      best = &loop;
    }
  }
  return best;
}
} // namespace

std::vector<SliceCentroid> RouteCentroids(const MeshSliceIndex& index, const LumenRouteGraph& graph,
  const std::vector<Eigen::Vector3d>& route, double spacing, CentroidReport& report,
  const Progress& progress)
{
  std::vector<SliceCentroid> centroids;
  if (route.empty())
  {
    return centroids;
  }
  std::vector<double> arcs{ 0.0 };
  for (size_t i = 1; i < route.size(); ++i)
  {
    arcs.push_back(arcs.back() + (route[i] - route[i - 1]).norm());
  }
  const double length = arcs.back();
  const int planes = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  const double voxel = graph.GetVoxelSize();
  for (int k = 0; k <= planes; ++k)
  {
    progress.Report(static_cast<double>(k) / (planes + 1));
    const double s = length * k / planes;
    const Eigen::Vector3d at = PointAtArc(route, arcs, s);
    const double radius = std::max(graph.Radius(at), 0.5 * voxel);
    const double half = std::max(spacing, radius);
    Eigen::Vector3d normal = PointAtArc(route, arcs, s + half) - PointAtArc(route, arcs, s - half);
    if (normal.norm() <= 0.0)
    {
      normal = route.back() - route.front();
    }
    normal.normalize();
    SliceCentroid c;
    c.Point = at;
    c.Normal = normal;
    c.EquivalentRadius = radius;
    c.Area = M_PI * radius * radius;
    c.Perimeter = 2.0 * M_PI * radius;
    c.Extent = radius;
    // The route's ends are the path's ends; between them, the loop the route passes through.
    bool fromLoop = false;
    if (k > 0 && k < planes)
    {
      ++report.Planes;
      const PlaneCut cut = index.Cut(at, normal, at, 3.0 * radius + 2.0 * spacing);
      const ContourLoop* loop = LoopAround(cut, normal, at);
      if (loop)
      {
        const double equivalent = std::sqrt(loop->Area / M_PI);
        fromLoop = (loop->Centroid - at).norm() <= 0.5 * radius + voxel &&
          equivalent <= 2.0 * radius + voxel;
        if (fromLoop)
        {
          c.Point = loop->Centroid;
          c.Area = loop->Area;
          c.Perimeter = loop->Perimeter;
          c.EquivalentRadius = equivalent;
          double extent = 0.0;
          for (const Eigen::Vector3d& p : loop->Points)
          {
            extent = std::max(extent, (p - loop->Centroid).norm());
          }
          c.Extent = extent;
        }
      }
      if (!fromLoop)
      {
        ++report.OffLinePlanes;
      }
    }
    centroids.push_back(c);
  }
  report.ReachedEnd = true;
  progress.Report(1.0);
  return centroids;
}

} // namespace path
} // namespace lumen
