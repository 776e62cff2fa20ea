// The route through a branching lumen (issue 12, "branch-aware paths"), found before any plane
// is cut. The lumen surface is rasterised onto an isotropic grid (vtkPolyDataToImageStencil), the
// inside voxels get their exact Euclidean distance to the outside (Felzenszwalb & Huttenlocher's
// separable transform), and a Dijkstra search over the 26-connected inside voxels, each step
// costing its length / distance^2, gives from a root the minimal route to every voxel: a route
// that keeps to the middle of each branch. Branch tips are found as in TEASAR (Sato et al. 2000):
// the farthest voxel (by route length) not yet near the tree, kept as a tip when the branch it
// adds is longer than about twice the radius where it joins (shorter ones are bumps of the wall),
// then everything within 1.5 radii of its route is marked as near the tree, until nothing is left.
// The route comes from the surface, so a surface made by another tool works as well as one of
// Lumen's masks.
#ifndef lumenRoute_h
#define lumenRoute_h

#include "lumenProgress.h"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace path
{

struct RouteOptions
{
  /// Grid spacing (mm); 0: the finest spacing with at most MaximumVoxels in the surface's box,
  /// but not finer than MinimumVoxelSize.
  double VoxelSize = 0.0;
  double MaximumVoxels = 6.0e6;
  double MinimumVoxelSize = 0.25;
};

struct BranchTip
{
  Eigen::Vector3d Point = Eigen::Vector3d::Zero();
  double RouteLength = 0.0; ///< mm from the root along the route
  double Radius = 0.0;      ///< median distance to the wall over the branch's last 20 mm
  int Voxel = -1;           ///< inside-voxel id
};

class LumenRouteGraph
{
public:
  /// Rasterises the closed surface and computes the distance map. Throws lumen::Error when the
  /// surface encloses no voxel.
  LumenRouteGraph(
    vtkPolyData* surface, const RouteOptions& options = {}, const Progress& progress = {});

  /// Routes from the inside voxel nearest `root` and finds the branch tips.
  void SetRoot(const Eigen::Vector3d& root, const Progress& progress = {});
  /// Without a start: routes from the deepest voxel, then re-roots at the tip of the widest
  /// branch (the top of the trachea, the aorta's inlet), whose point is returned.
  Eigen::Vector3d SetRootAtWidestTip(const Progress& progress = {});
  /// After SetRootAtWidestTip: re-roots at the open end of the lumen (the root's or a tip)
  /// nearest `point` along the lumen (a segmentation seed), whose point is returned.
  Eigen::Vector3d SetRootAtEndNearest(const Eigen::Vector3d& point, const Progress& progress = {});

  /// The tips found from the current root (the root's own end excluded), farthest first.
  const std::vector<BranchTip>& GetTips() const { return this->Tips; }
  /// The route (mm) from the root to the inside voxel nearest `to`, smoothed over a few voxels.
  std::vector<Eigen::Vector3d> RouteTo(const Eigen::Vector3d& to, bool trimStart = false) const;
  /// The route to an inside voxel, its end (and its start, with `trimStart`) pulled back out of
  /// the cap at a branch's tip.
  std::vector<Eigen::Vector3d> RouteToVoxel(int voxel, bool trimStart = false) const;
  /// Distance to the wall (mm) at the inside voxel nearest `point`.
  double Radius(const Eigen::Vector3d& point) const;
  /// The inside voxel nearest `point` (-1: none), and its centre.
  int NearestVoxel(const Eigen::Vector3d& point) const;
  Eigen::Vector3d VoxelCenter(int voxel) const;
  double GetDistance(int voxel) const { return this->Distance[static_cast<size_t>(voxel)]; }
  double GetVoxelSize() const { return this->Spacing; }
  size_t GetNumberOfInsideVoxels() const { return this->Voxels.size(); }
  /// The inside voxel, among those the root reaches, whose largest inscribed ball comes nearest
  /// `target` (a point outside the lumen): the middle of the branch whose wall is nearest it.
  /// `wallDistance` is that ball's distance to the target (mm).
  int VoxelFacing(const Eigen::Vector3d& target, double& wallDistance) const;

private:
  void Route(const Progress& progress);
  void FindTips(const Progress& progress);
  void MarkNear(int voxel, double radius, std::vector<std::uint8_t>& near) const;
  std::int64_t GridIndex(int i, int j, int k) const;

  double Spacing = 1.0;
  Eigen::Vector3d Origin = Eigen::Vector3d::Zero();
  int Dimensions[3] = { 0, 0, 0 };
  std::vector<std::int32_t> IdOf;   // grid -> inside-voxel id, -1 outside
  std::vector<std::int64_t> Voxels; // inside-voxel id -> grid index
  std::vector<float> Distance;      // mm to the outside
  std::vector<float> Cost;          // from the root
  std::vector<float> Length;        // mm from the root along the route
  std::vector<std::int32_t> Parent;
  int Root = -1;
  std::vector<BranchTip> Tips;
};

} // namespace path
} // namespace lumen

#endif
