// The airway and colon phantoms' analytic anatomy: a tree of tubular branches, each a chain of
// round cones (the convex hull of two balls, one per centreline node and its radius). The lumen
// is the union of the round cones, so whether a point is inside is exact and closed-form (the
// signed distance to a round cone, minimised over the cones), and the true centreline of each
// branch is its chain of nodes. The airway is a bronchial tree whose radii follow Murray's law
// (r_parent^3 = sum of r_child^3) and whose branching angles are the ones that minimise the work
// of the flow for those radii (Murray 1926); the colon is one branch from the rectum to the
// cecum with the flexures and haustral folds.
//
// Coordinates are millimetres relative to the centre of the phantom's field of view, along the
// LPS axes (x: patient left, y: posterior, z: superior).
#ifndef lumenPhantomTubes_h
#define lumenPhantomTubes_h

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lumen
{
namespace phantom
{

struct TubeNode
{
  Eigen::Vector3d Point{ 0, 0, 0 };
  double Radius = 0.0; ///< lumen radius (mm)
  double S = 0.0;      ///< arc length from the branch's first node (mm; set by Finalise)
};

struct TubeBranch
{
  std::string Name;
  int Parent = -1;             ///< index of the parent branch; -1 for the root
  int Generation = 0;          ///< 0 for the root (the trachea)
  double Wall = 0.0;           ///< wall thickness (mm)
  std::vector<TubeNode> Nodes; ///< the centreline; a child's first node is its parent's last
  std::vector<int> Children;

  double Length() const;
};

/// A named stretch of a branch along its arc length, [Begin, End] mm.
struct TubeSegment
{
  std::string Name;
  int Branch = 0;
  double Begin = 0.0;
  double End = 0.0;
};

/// The nearest round cone to a point.
struct TubeDistance
{
  double Distance = 0.0; ///< signed distance to the lumen wall: negative inside (mm)
  int Branch = -1;
  int Node = 0;                      ///< the cone from Nodes[Node] to Nodes[Node + 1]
  double S = 0.0;                    ///< arc length along the branch of the nearest axis point (mm)
  double Wall = 0.0;                 ///< the branch's wall thickness (mm)
  Eigen::Vector3d Normal{ 0, 0, 1 }; ///< unit direction from the axis to the point
};

/// The signed distance from `x` to the round cone with axis a -> b and radii ra, rb (exact,
/// negative inside). `t` gets the parameter in [0, 1] of the nearest axis point.
double RoundConeDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
  const Eigen::Vector3d& b, double ra, double rb, double& t);

class TubeTree
{
public:
  std::vector<TubeBranch> Branches;
  std::vector<TubeSegment> Segments; ///< named stretches (the colon's parts)

  Eigen::Vector3d Extent{ 0, 0, 0 }; ///< size of the walls' bounding box (mm; by Finalise)

  /// Centres the walls' bounding box on the origin, sets each node's arc length and each
  /// branch's children from the parents.
  void Finalise();
  /// The nearest cone over every branch (the slow reference; the rasteriser visits only the
  /// cones near each slice).
  TubeDistance Evaluate(const Eigen::Vector3d& x) const;
  /// Cone `node` of branch `branch` only.
  TubeDistance Evaluate(const Eigen::Vector3d& x, int branch, int node) const;
  bool IsInside(const Eigen::Vector3d& x) const { return this->Evaluate(x).Distance < 0.0; }
  /// Sum of every branch's centreline length (mm).
  double TotalLength() const;
  /// Largest generation of any branch.
  int Generations() const;
  /// The branches from the root to `branch`, in order.
  std::vector<int> Route(int branch) const;
  /// The leaves (branches without children).
  std::vector<int> Leaves() const;
  /// The sum over the cones of their frustum volume (the overlap of consecutive cones at a node
  /// and of a child inside its parent's last ball are not subtracted) (mm^3).
  double NominalVolumeMm3() const;
};

/// The bronchial tree: the trachea (radius 9 mm, 100 mm long) and binary splits down to
/// `generations` (>= 1), the trachea being generation 0. Murray's law at every split with
/// unequal children (the larger takes 55 % of the parent's r^3), each child turned from its
/// parent's axis by Murray's optimal angle, the plane of each split turned about 90 degrees
/// from the one before; a branch is 2.8 of its diameters long and its wall 1/6 of its radius
/// (the trachea's 1.5 mm).
TubeTree MakeAirwayTree(int generations = 4);

/// The colon from the rectum to the cecum (about 1.3 m): rectum, sigmoid colon, descending
/// colon, splenic flexure, transverse colon, hepatic flexure, ascending colon and cecum, gas
/// distended (radius 16 to 30 mm) with ring-shaped haustral folds every 25 mm outside the
/// rectum. With `collapsed`, a stretch of the descending and of the sigmoid colon narrows to a
/// 3 mm gas channel. Nodes every 1 mm along a smooth curve.
TubeTree MakeColon(bool collapsed);

/// The tree of the airway or colon phantom (built once).
const TubeTree& OrganTree(const std::string& organ, bool collapsed = false);

} // namespace phantom
} // namespace lumen

#endif
