// The bronchial tree of the airway phantom (lumenPhantomTubes.h).
#include "lumenPhantomTubes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumen
{
namespace phantom
{
namespace
{

constexpr double TracheaRadius = 9.0;
constexpr double TracheaLength = 100.0;
constexpr double LargerShare = 0.55; ///< the larger child's share of the parent's r^3
constexpr double LengthPerDiameter = 2.8;

/// Murray's optimal angle between the parent's axis and a child of radius `r1` whose sibling has
/// radius `r2` (the minimum of the flow's work: cos = (r0^4 + r1^4 - r2^4) / (2 r0^2 r1^2)).
double MurrayAngle(double r0, double r1, double r2)
{
  const double c =
    (std::pow(r0, 4) + std::pow(r1, 4) - std::pow(r2, 4)) / (2.0 * r0 * r0 * r1 * r1);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

struct Builder
{
  TubeTree Tree;
  int Generations = 4;

  int Add(const std::string& name, int parent, int generation, const Eigen::Vector3d& start,
    const Eigen::Vector3d& direction, double radius, double length)
  {
    TubeBranch b;
    b.Name = name;
    b.Parent = parent;
    b.Generation = generation;
    b.Wall = radius / 6.0;
    b.Nodes.push_back({ start, radius });
    b.Nodes.push_back({ start + length * direction, radius });
    this->Tree.Branches.push_back(b);
    return static_cast<int>(this->Tree.Branches.size()) - 1;
  }

  /// Splits branch `index` in the plane through its axis with normal `normal`; the larger child
  /// turns towards `outward` (away from the tree's axis), so the subtrees spread apart.
  void Split(int index, const Eigen::Vector3d& normal)
  {
    const TubeBranch parent = this->Tree.Branches[static_cast<size_t>(index)];
    if (parent.Generation >= this->Generations)
    {
      return;
    }
    const Eigen::Vector3d end = parent.Nodes.back().Point;
    const Eigen::Vector3d d = (end - parent.Nodes.front().Point).normalized();
    const double r0 = parent.Nodes.back().Radius;
    const double r1 = r0 * std::cbrt(LargerShare);
    const double r2 = r0 * std::cbrt(1.0 - LargerShare);
    const double a1 = MurrayAngle(r0, r1, r2);
    const double a2 = MurrayAngle(r0, r2, r1);
    Eigen::Vector3d side = normal.cross(d).normalized();
    Eigen::Vector3d outward(end.x(), end.y(), 0.0);
    if (parent.Generation == 0)
    {
      outward = Eigen::Vector3d(-1.0, 0.0, 0.0); // the right main bronchus is the larger
    }
    if (side.dot(outward) < 0.0)
    {
      side = -side;
    }
    const Eigen::Vector3d d1 = std::cos(a1) * d + std::sin(a1) * side;
    const Eigen::Vector3d d2 = std::cos(a2) * d - std::sin(a2) * side;
    const int generation = parent.Generation + 1;
    const std::string prefix = parent.Generation == 0 ? "" : parent.Name + ".";
    const int c1 = this->Add(parent.Generation == 0 ? "right main bronchus" : prefix + "1", index,
      generation, end, d1, r1, 2.0 * LengthPerDiameter * r1);
    const int c2 = this->Add(parent.Generation == 0 ? "left main bronchus" : prefix + "2", index,
      generation, end, d2, r2, 2.0 * LengthPerDiameter * r2);
    // The next split's plane holds the child's axis and this plane's normal: turned 90 degrees.
    this->Split(c1, d1.cross(normal).normalized());
    this->Split(c2, d2.cross(normal).normalized());
  }
};

} // namespace

TubeTree MakeAirwayTree(int generations)
{
  Builder builder;
  builder.Generations = std::max(1, generations);
  const int trachea = builder.Add("trachea", -1, 0, Eigen::Vector3d(0.0, 0.0, 0.0),
    Eigen::Vector3d(0.0, 0.0, -1.0), TracheaRadius, TracheaLength);
  // The carina splits in the coronal plane (normal: anterior-posterior).
  builder.Split(trachea, Eigen::Vector3d(0.0, 1.0, 0.0));
  TubeTree tree = std::move(builder.Tree);
  tree.Finalise();
  return tree;
}

} // namespace phantom
} // namespace lumen
