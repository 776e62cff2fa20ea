// Cutting a triangle mesh with many planes, fast: the core of vtkLumenSliceCentroids (report,
// section "automated path": cut the mesh with planes, take each cross-section's centroid).
// The triangles are sorted once along a Morton curve and grouped into a bounding-volume
// hierarchy of boxes, so a plane visits only the boxes it crosses (and, when a ball is given,
// that lie near the previous centroid) instead of every triangle. The cut segments are chained
// into contour loops by the mesh edges they cross, and each closed loop gets its area-weighted
// polygon centroid, area and perimeter.
#ifndef lumenSlicing_h
#define lumenSlicing_h

#include "lumenProgress.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace lumen
{
namespace path
{

/// One contour of a plane cut: points in order; Closed when the chain returned to its start.
struct ContourLoop
{
  std::vector<Eigen::Vector3d> Points;
  bool Closed = false;
  /// For closed loops (see LoopProperties).
  Eigen::Vector3d Centroid = Eigen::Vector3d::Zero();
  double Area = 0.0;
  double Perimeter = 0.0;
  /// Sum over the loop's segments of length * n n^T, n the unit normal of the triangle cut:
  /// its smallest eigenvector is the direction the wall runs there (a tube's or a funnel's axis).
  Eigen::Matrix3d WallTensor = Eigen::Matrix3d::Zero();
  /// The triangles the loop crosses (ids in the index's order): where the next, nearby plane's
  /// contour is traced from (MeshSliceIndex::Trace).
  std::vector<int> Triangles;
};

/// The result of one cut.
struct PlaneCut
{
  std::vector<ContourLoop> Loops;
  /// Mesh edges crossed by more than two cut segments (a non-manifold edge on the plane).
  int NonManifoldEdges = 0;
  /// Triangles the plane crossed.
  int Triangles = 0;
};

/// Area-weighted centroid, area (of the loop projected on the plane) and perimeter of a closed
/// planar polygon with the plane's unit normal.
void LoopProperties(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal,
  Eigen::Vector3d& centroid, double& area, double& perimeter);

/// True when `point`, projected on the plane of the loop (unit normal), lies inside the polygon.
bool LoopContains(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal,
  const Eigen::Vector3d& point);

/// Mean and unit principal axis (largest variance) of a point set.
void PrincipalAxis(
  const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& mean, Eigen::Vector3d& axis);

class MeshSliceIndex
{
public:
  /// `points`: xyz triples; `triangles`: vertex-id triples. With `hierarchy` builds the box
  /// hierarchy (linear: a radix sort); without it Cut scans every triangle, for meshes that are
  /// cut through Trace (BuildAdjacency) all but once. Reports progress every 2^18 triangles
  /// (CancelledError when cancelled).
  MeshSliceIndex(std::vector<double> points, std::vector<std::array<int, 3>> triangles,
    bool hierarchy = true, const Progress& progress = {});

  /// Builds the triangles' edge neighbours (the dual graph of Lumen::Mesh), which Trace walks.
  void BuildAdjacency(const Progress& progress = {});
  bool HasAdjacency() const { return !this->EdgeNeighbor.empty(); }
  bool HasHierarchy() const { return !this->Nodes.empty(); }

  /// Seeds for Trace where there is no nearby loop yet: the triangles around the vertex nearest
  /// to `point` (a scan of the vertices and of the triangles, far cheaper than a cut of them all).
  std::vector<int> SeedsNear(const Eigen::Vector3d& point) const;

  /// The contour of the plane through `origin` with unit `normal` that runs near `seeds` (the
  /// triangles of a nearby plane's loop), traced through edge neighbours: from a few seeds it
  /// walks towards the plane to a triangle the plane crosses, then follows the crossed edges
  /// around. It touches only the contour's triangles (and the few on the way to it). Returns a
  /// closed loop (with its properties) in `loop`, or false when the walk found no crossed
  /// triangle or the contour reached a boundary or non-manifold edge: then Cut is the fallback.
  /// Needs BuildAdjacency.
  bool Trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
    const std::vector<int>& seeds, ContourLoop& loop) const;

  /// Cuts with the plane through `origin` with unit `normal`. With ballRadius > 0 only the
  /// triangles whose box meets the ball (ballCenter, ballRadius) are cut, so loops that leave
  /// the ball come back open. Closed loops get their properties.
  PlaneCut Cut(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
    const Eigen::Vector3d& ballCenter = Eigen::Vector3d::Zero(), double ballRadius = -1.0) const;

  size_t GetNumberOfTriangles() const { return this->Triangles.size(); }
  const std::vector<double>& GetPoints() const { return this->Points; }
  /// The triangles, in the index's (Morton) order.
  const std::vector<std::array<int, 3>>& GetTriangles() const { return this->Triangles; }
  /// Diagonal of the mesh's bounding box.
  double GetDiagonal() const { return this->Diagonal; }

private:
  struct Box
  {
    float Min[3];
    float Max[3];
  };
  struct Segment
  {
    std::uint64_t Edge[2];
    Eigen::Vector3d Point[2];
    Eigen::Vector3d Normal; // of the triangle, unit
    int Triangle;
  };

  void CutTriangle(int triangle, const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
    std::vector<Segment>& segments) const;

  std::vector<double> Points;
  std::vector<std::array<int, 3>> Triangles; // in Morton order
  std::vector<Box> Nodes;                    // all levels, leaves first
  std::vector<size_t> LevelOffsets;          // start of each level in Nodes
  std::vector<std::int32_t> EdgeNeighbor;    // 3 per triangle, see lumen::mesh::DualGraph
  double Diagonal = 0.0;
  static constexpr int LeafSize = 8;
};

} // namespace path
} // namespace lumen

#endif
