// The lumen wall as a bounding-volume hierarchy (median split; every node bounded by an
// axis-aligned and an oriented box) over its triangles, for the endoscope's collision: the
// closest wall point, its distance and the wall normal, and the first wall hit along a segment.
// VTK's cell locators answer the same question, but evaluate every candidate through
// GetCell/EvaluatePosition; on a 4-million-triangle tube they take 0.3-15 ms per query, too slow
// for one query per camera step. Here each candidate is a direct point-triangle test (Ericson,
// Real-Time Collision Detection, 2005, section 5.1.5) and whole nodes are skipped once their
// bound is beyond the best point found so far, so the answer is exact: about 25 us per query
// inside that tube, 0.6 ms on its axis, where the whole ring of wall is equally far, unless a
// small relative tolerance lets it stop at a wall point within it (BenchmarkEndoscope).
#ifndef lumenWallLocator_h
#define lumenWallLocator_h

#include <Eigen/Geometry>

#include <vtkType.h>

#include <array>
#include <cstdint>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace rendering
{

/// The wall point nearest to a query point.
struct WallPoint
{
  Eigen::Vector3d Point = Eigen::Vector3d::Zero(); ///< closest point on the wall (mm)
  /// Unit normal of the closest triangle as the surface is oriented (outward for Lumen's
  /// surfaces); zero for a degenerate triangle.
  Eigen::Vector3d Normal = Eigen::Vector3d::Zero();
  double Distance = 0.0;   ///< unsigned distance from the query point to Point (mm)
  vtkIdType Triangle = -1; ///< the triangle's index among the surface's triangles
};

class WallLocator
{
public:
  /// Builds the hierarchy once (polygons are triangulated first when needed; strips, lines and
  /// vertices are ignored). Throws lumen::Error for a surface without triangles.
  explicit WallLocator(vtkPolyData* surface);

  /// The closest wall point of `x`: exact with `relativeTolerance` 0; otherwise a wall point no
  /// farther than (1 + relativeTolerance) times the exact distance, and still the exact one when
  /// the wall is nearer than `exactWithin` (mm). The tolerance lets the search skip the nodes
  /// that could only be a little nearer, which matters where much of the wall is about equally
  /// far: all around a point on a tube's axis an exact search tests the whole ring of wall
  /// (BenchmarkEndoscope, 4M-triangle tube: 0.6 ms exact on the axis, 31 us at 1 %).
  WallPoint FindClosestPoint(
    const Eigen::Vector3d& x, double relativeTolerance = 0.0, double exactWithin = 0.0) const;

  /// The first wall hit on the segment origin + t * direction, 0 < t <= length (direction need
  /// not be unit length; t is in its units). Returns false when the segment hits no triangle.
  bool IntersectSegment(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
    double length, double& t) const;

  /// Whether the segment origin + t * direction, 0 < t <= length, meets any triangle: stops at
  /// the first one found, so it is cheaper than IntersectSegment for a line-of-sight test.
  bool HitsSegment(
    const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const;

  vtkIdType GetNumberOfTriangles() const { return static_cast<vtkIdType>(this->Triangles.size()); }
  /// Bytes held by the hierarchy, the triangles and the copied points.
  size_t GetMemorySize() const;

private:
  /// A node of the hierarchy: an axis-aligned box and an oriented box (axes from the principal
  /// directions of its vertices, so on a patch of wall one axis is the wall normal and the box
  /// is thin: seen from the axis of a tube, a patch is nearly as far as its axis-aligned box is
  /// wide, but the oriented box is as thin as the patch's sag). Both bound the distance. Leaves
  /// (Count > 0) hold triangles [Offset, Offset + Count); an inner node's first child follows it
  /// and its second child is node Offset. Single precision; the extents are measured with the
  /// stored axes and rounded outwards, so the bound stays conservative.
  struct Node
  {
    float Lower[3]; ///< axis-aligned box: tighter than the oriented one high in the tree
    float Upper[3];
    float Center[3];
    float Axes[3][3]; ///< rows: unit axes
    float Half[3];    ///< half extents along the axes
    std::uint32_t Offset;
    std::uint32_t Count;
  };

  /// Sums over a node's vertices (with repeats) for its principal axes, merged bottom-up.
  struct Moments
  {
    double Count = 0.0;
    Eigen::Vector3d Sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d Outer = Eigen::Matrix3d::Zero();
  };

  Moments Build(std::uint32_t begin, std::uint32_t end, std::vector<float>& centroids);
  /// Sets the node's axes from `moments` and its box around `count` points.
  static void FitBox(Node& node, const Moments& moments, const Eigen::Vector3d* points, int count);
  /// The eight corners of a node's box.
  static void Corners(const Node& node, Eigen::Vector3d* corners);
  /// A lower bound of the squared distance from x to the node's triangles.
  static double LowerBound2(const Node& node, const Eigen::Vector3d& x);
  static bool SegmentHitsBox(
    const Node& node, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tMax);
  /// The first hit on the segment, or any hit at all when `anyHit`.
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length,
    bool anyHit, double& t) const;

  std::vector<Eigen::Vector3d> Points;
  std::vector<std::array<std::uint32_t, 3>> Triangles; ///< in hierarchy order
  std::vector<std::uint32_t> TriangleIds;              ///< hierarchy order -> surface order
  std::vector<Node> Nodes;
  std::vector<Eigen::Vector3d> Scratch; ///< vertices of the node being fitted (build only)
};

} // namespace rendering
} // namespace lumen

#endif
