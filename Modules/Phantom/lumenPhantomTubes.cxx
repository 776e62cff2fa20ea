#include "lumenPhantomTubes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace lumen
{
namespace phantom
{

double TubeBranch::Length() const
{
  double length = 0.0;
  for (size_t i = 1; i < this->Nodes.size(); ++i)
  {
    length += (this->Nodes[i].Point - this->Nodes[i - 1].Point).norm();
  }
  return length;
}

double RoundConeDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
  const Eigen::Vector3d& b, double ra, double rb, double& t)
{
  // The exact distance to the convex hull of the balls (a, ra) and (b, rb) (as in Quilez's
  // round cone): the nearest point lies on one of the two spheres or on the cone tangent to both.
  const Eigen::Vector3d ba = b - a;
  const double l2 = ba.squaredNorm();
  const Eigen::Vector3d pa = x - a;
  if (l2 < 1e-18)
  {
    t = 0.0;
    return pa.norm() - std::max(ra, rb);
  }
  const double rr = ra - rb;
  const double a2 = l2 - rr * rr;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0.0 ? 1.0 : (rr < 0.0 ? -1.0 : 0.0)) * rr * rr * x2;
  t = std::clamp(y / l2, 0.0, 1.0);
  if (a2 <= 0.0)
  {
    // One ball holds the other: the hull is the larger ball.
    t = ra >= rb ? 0.0 : 1.0;
    return (ra >= rb ? pa.norm() - ra : (x - b).norm() - rb);
  }
  if ((z > 0.0 ? 1.0 : (z < 0.0 ? -1.0 : 0.0)) * a2 * z2 > k)
  {
    t = 1.0;
    return std::sqrt(x2 + z2) / l2 - rb;
  }
  if ((y > 0.0 ? 1.0 : (y < 0.0 ? -1.0 : 0.0)) * a2 * y2 < k)
  {
    t = 0.0;
    return std::sqrt(x2 + y2) / l2 - ra;
  }
  return (std::sqrt(x2 * a2 / l2) + y * rr) / l2 - ra;
}

void TubeTree::Finalise()
{
  // Centre the bounding box of the walls on the origin.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const TubeBranch& b : this->Branches)
  {
    for (const TubeNode& n : b.Nodes)
    {
      const Eigen::Vector3d reach = Eigen::Vector3d::Constant(n.Radius + b.Wall);
      lo = lo.cwiseMin(n.Point - reach);
      hi = hi.cwiseMax(n.Point + reach);
    }
  }
  const Eigen::Vector3d middle = 0.5 * (lo + hi);
  this->Extent = hi - lo;
  for (TubeBranch& b : this->Branches)
  {
    for (TubeNode& n : b.Nodes)
    {
      n.Point -= middle;
    }
  }
  for (TubeBranch& b : this->Branches)
  {
    b.Children.clear();
    double s = 0.0;
    for (size_t i = 0; i < b.Nodes.size(); ++i)
    {
      s += i > 0 ? (b.Nodes[i].Point - b.Nodes[i - 1].Point).norm() : 0.0;
      b.Nodes[i].S = s;
    }
  }
  for (size_t b = 0; b < this->Branches.size(); ++b)
  {
    const int parent = this->Branches[b].Parent;
    if (parent >= 0)
    {
      this->Branches[static_cast<size_t>(parent)].Children.push_back(static_cast<int>(b));
    }
  }
}

TubeDistance TubeTree::Evaluate(const Eigen::Vector3d& x, int branch, int node) const
{
  const TubeBranch& b = this->Branches[static_cast<size_t>(branch)];
  const TubeNode& n0 = b.Nodes[static_cast<size_t>(node)];
  const TubeNode& n1 = b.Nodes[static_cast<size_t>(node) + 1];
  TubeDistance result;
  double t = 0.0;
  result.Distance = RoundConeDistance(x, n0.Point, n1.Point, n0.Radius, n1.Radius, t);
  result.Branch = branch;
  result.Node = node;
  result.Wall = b.Wall;
  const Eigen::Vector3d axis = n0.Point + t * (n1.Point - n0.Point);
  result.S = n0.S + t * (n1.S - n0.S);
  const Eigen::Vector3d away = x - axis;
  const double norm = away.norm();
  if (norm > 1e-12)
  {
    result.Normal = away / norm;
  }
  return result;
}

TubeDistance TubeTree::Evaluate(const Eigen::Vector3d& x) const
{
  TubeDistance best;
  best.Distance = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b < this->Branches.size(); ++b)
  {
    const auto& nodes = this->Branches[b].Nodes;
    for (size_t i = 0; i + 1 < nodes.size(); ++i)
    {
      double t = 0.0;
      const double d = RoundConeDistance(
        x, nodes[i].Point, nodes[i + 1].Point, nodes[i].Radius, nodes[i + 1].Radius, t);
      if (d < best.Distance)
      {
        best = this->Evaluate(x, static_cast<int>(b), static_cast<int>(i));
      }
    }
  }
  return best;
}

double TubeTree::TotalLength() const
{
  double length = 0.0;
  for (const TubeBranch& b : this->Branches)
  {
    length += b.Length();
  }
  return length;
}

int TubeTree::Generations() const
{
  int generations = 0;
  for (const TubeBranch& b : this->Branches)
  {
    generations = std::max(generations, b.Generation);
  }
  return generations;
}

std::vector<int> TubeTree::Route(int branch) const
{
  std::vector<int> route;
  for (int b = branch; b >= 0; b = this->Branches[static_cast<size_t>(b)].Parent)
  {
    route.push_back(b);
  }
  std::reverse(route.begin(), route.end());
  return route;
}

std::vector<int> TubeTree::Leaves() const
{
  std::vector<int> leaves;
  for (size_t b = 0; b < this->Branches.size(); ++b)
  {
    if (this->Branches[b].Children.empty())
    {
      leaves.push_back(static_cast<int>(b));
    }
  }
  return leaves;
}

double TubeTree::NominalVolumeMm3() const
{
  constexpr double pi = 3.14159265358979323846;
  double volume = 0.0;
  for (const TubeBranch& b : this->Branches)
  {
    for (size_t i = 0; i + 1 < b.Nodes.size(); ++i)
    {
      const double h = (b.Nodes[i + 1].Point - b.Nodes[i].Point).norm();
      const double r0 = b.Nodes[i].Radius, r1 = b.Nodes[i + 1].Radius;
      volume += pi * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
    }
  }
  return volume;
}

} // namespace phantom
} // namespace lumen
