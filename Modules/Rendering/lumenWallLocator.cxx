#include "lumenWallLocator.h"

#include "lumenError.h"

#include <Eigen/Eigenvalues>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumen
{
namespace rendering
{

namespace
{

// Leaves of 32 triangles: testing a triangle costs less than visiting a node (a cache miss), so
// bigger leaves measured faster on the 4M tube (4: 38 us, 16: 30 us, 32: 27 us, 64: 26 us
// at 4 mm from the wall) and take less memory.
constexpr std::uint32_t LeafSize = 32;
// Inner nodes up to this many triangles get boxes fitted to their vertices, not to their
// children's boxes.
constexpr std::uint32_t ExactFitMaximum = 4096;
constexpr int StackSize = 128; // the tree is a median split, so at most about log2(n) deep

Eigen::Vector3d ClosestOnSegment(
  const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// Ericson's closest point on triangle abc by Voronoi regions (Real-Time Collision Detection,
// 5.1.5); a degenerate triangle falls back to its edges.
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
  const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
  {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0))
  {
    const Eigen::Vector3d candidates[3] = { ClosestOnSegment(p, a, b), ClosestOnSegment(p, b, c),
      ClosestOnSegment(p, c, a) };
    return *std::min_element(std::begin(candidates), std::end(candidates),
      [&p](const Eigen::Vector3d& u, const Eigen::Vector3d& v)
      { return (p - u).squaredNorm() < (p - v).squaredNorm(); });
  }
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

float RoundDown(double v)
{
  const float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                    : f;
}

float RoundUp(double v)
{
  const float f = static_cast<float>(v);
  return static_cast<double>(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

vtkSmartPointer<vtkPolyData> Triangulated(vtkPolyData* surface)
{
  bool onlyTriangles = surface->GetNumberOfStrips() == 0;
  auto it = vtk::TakeSmartPointer(surface->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); onlyTriangles && !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(n, ids);
    onlyTriangles = n == 3;
  }
  if (onlyTriangles)
  {
    return surface;
  }
  vtkNew<vtkTriangleFilter> triangulate;
  triangulate->SetInputData(surface);
  triangulate->PassVertsOff();
  triangulate->PassLinesOff();
  triangulate->Update();
  return triangulate->GetOutput();
}

} // namespace

WallLocator::WallLocator(vtkPolyData* input)
{
  if (!input || !input->GetPoints() || input->GetNumberOfPolys() + input->GetNumberOfStrips() == 0)
  {
    throw Error("wall locator: the surface has no triangles");
  }
  vtkSmartPointer<vtkPolyData> surface = Triangulated(input);
  const vtkIdType numberOfPoints = surface->GetNumberOfPoints();
  this->Points.resize(static_cast<size_t>(numberOfPoints));
  for (vtkIdType i = 0; i < numberOfPoints; ++i)
  {
    surface->GetPoint(i, this->Points[static_cast<size_t>(i)].data());
  }
  auto it = vtk::TakeSmartPointer(surface->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(n, ids);
    if (n == 3)
    {
      this->Triangles.push_back({ static_cast<std::uint32_t>(ids[0]),
        static_cast<std::uint32_t>(ids[1]), static_cast<std::uint32_t>(ids[2]) });
    }
  }
  if (this->Triangles.empty())
  {
    throw Error("wall locator: the surface has no triangles");
  }
  const auto count = static_cast<std::uint32_t>(this->Triangles.size());
  std::vector<float> centroids(3 * static_cast<size_t>(count));
  for (std::uint32_t i = 0; i < count; ++i)
  {
    const auto& t = this->Triangles[i];
    const Eigen::Vector3d c = (this->Points[t[0]] + this->Points[t[1]] + this->Points[t[2]]) / 3.0;
    for (int k = 0; k < 3; ++k)
    {
      centroids[3 * i + k] = static_cast<float>(c[k]);
    }
  }
  this->TriangleIds.resize(count);
  for (std::uint32_t i = 0; i < count; ++i)
  {
    this->TriangleIds[i] = i;
  }
  this->Nodes.reserve(2 * (count / LeafSize + 1));
  this->Build(0, count, centroids);
  this->Scratch = {};
  std::vector<std::array<std::uint32_t, 3>> ordered(count);
  for (std::uint32_t i = 0; i < count; ++i)
  {
    ordered[i] = this->Triangles[this->TriangleIds[i]];
  }
  this->Triangles = std::move(ordered);
}

WallLocator::Moments WallLocator::Build(
  std::uint32_t begin, std::uint32_t end, std::vector<float>& centroids)
{
  const auto index = static_cast<std::uint32_t>(this->Nodes.size());
  this->Nodes.emplace_back();
  float lower[3] = { std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
    std::numeric_limits<float>::max() };
  float upper[3] = { -lower[0], -lower[1], -lower[2] };
  for (std::uint32_t i = begin; i < end; ++i)
  {
    const float* c = &centroids[3 * static_cast<size_t>(this->TriangleIds[i])];
    for (int k = 0; k < 3; ++k)
    {
      lower[k] = std::min(lower[k], c[k]);
      upper[k] = std::max(upper[k], c[k]);
    }
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
  {
    axis = upper[k] - lower[k] > upper[axis] - lower[axis] ? k : axis;
  }
  Node node{};
  Moments moments;
  // At most LeafSize * 3 vertices of a leaf or 16 corners of two children.
  std::array<Eigen::Vector3d, 3 * LeafSize + 16> points;
  int count = 0;
  if (end - begin <= LeafSize || upper[axis] == lower[axis])
  {
    for (std::uint32_t i = begin; i < end; ++i)
    {
      for (const std::uint32_t v : this->Triangles[this->TriangleIds[i]])
      {
        const Eigen::Vector3d& p = this->Points[v];
        moments.Count += 1.0;
        moments.Sum += p;
        moments.Outer += p * p.transpose();
        points[count++] = p;
      }
    }
    node.Offset = begin;
    node.Count = end - begin;
  }
  else
  {
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(this->TriangleIds.begin() + begin, this->TriangleIds.begin() + middle,
      this->TriangleIds.begin() + end,
      [&centroids, axis](std::uint32_t a, std::uint32_t b)
      {
        return centroids[3 * static_cast<size_t>(a) + axis] <
          centroids[3 * static_cast<size_t>(b) + axis];
      });
    const Moments first = this->Build(begin, middle, centroids);
    const auto second = static_cast<std::uint32_t>(this->Nodes.size());
    const Moments other = this->Build(middle, end, centroids);
    moments.Count = first.Count + other.Count;
    moments.Sum = first.Sum + other.Sum;
    moments.Outer = first.Outer + other.Outer;
    node.Offset = second;
    node.Count = 0;
  }
  if (node.Count == 0 && end - begin <= ExactFitMaximum)
  {
    // Low in the tree, the box is fitted to the vertices themselves: boxes around the children's
    // corners grow looser with every level, and these levels decide how much wall a query opens.
    std::vector<Eigen::Vector3d>& vertices = this->Scratch;
    vertices.clear();
    for (std::uint32_t i = begin; i < end; ++i)
    {
      for (const std::uint32_t v : this->Triangles[this->TriangleIds[i]])
      {
        vertices.push_back(this->Points[v]);
      }
    }
    FitBox(node, moments, vertices.data(), static_cast<int>(vertices.size()));
  }
  else
  {
    if (node.Count == 0)
    {
      // The children's corners enclose their triangles, so a box around them encloses the
      // node's.
      Corners(this->Nodes[index + 1], &points[0]);
      Corners(this->Nodes[node.Offset], &points[8]);
      count = 16;
    }
    FitBox(node, moments, points.data(), count);
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  if (node.Count > 0)
  {
    for (int i = 0; i < count; ++i)
    {
      lo = lo.cwiseMin(points[i]);
      hi = hi.cwiseMax(points[i]);
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    node.Lower[k] = node.Count > 0
      ? RoundDown(lo[k])
      : std::min(this->Nodes[index + 1].Lower[k], this->Nodes[node.Offset].Lower[k]);
    node.Upper[k] = node.Count > 0
      ? RoundUp(hi[k])
      : std::max(this->Nodes[index + 1].Upper[k], this->Nodes[node.Offset].Upper[k]);
  }
  this->Nodes[index] = node;
  return moments;
}

void WallLocator::FitBox(
  Node& node, const Moments& moments, const Eigen::Vector3d* points, int count)
{
  const Eigen::Vector3d mean = moments.Sum / moments.Count;
  const Eigen::Matrix3d covariance = moments.Outer / moments.Count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance); // closed form: the axes need not be accurate, only stored
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (solver.info() != Eigen::Success || !axes.allFinite())
  {
    axes.setIdentity();
  }
  Eigen::Matrix3d stored; // the axes as the node keeps them: the box is measured with these
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      node.Axes[k][j] = static_cast<float>(axes(j, k));
      stored(k, j) = node.Axes[k][j];
    }
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int i = 0; i < count; ++i)
  {
    const Eigen::Vector3d q = stored * (points[i] - mean);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d center = mean + stored.transpose() * (0.5 * (lo + hi));
  Eigen::Vector3d storedCenter;
  for (int k = 0; k < 3; ++k)
  {
    node.Center[k] = static_cast<float>(center[k]);
    storedCenter[k] = node.Center[k];
  }
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i)
  {
    half = half.cwiseMax((stored * (points[i] - storedCenter)).cwiseAbs());
  }
  for (int k = 0; k < 3; ++k)
  {
    node.Half[k] = RoundUp(half[k]);
  }
}

void WallLocator::Corners(const Node& node, Eigen::Vector3d* corners)
{
  for (int corner = 0; corner < 8; ++corner)
  {
    Eigen::Vector3d p(node.Center[0], node.Center[1], node.Center[2]);
    for (int k = 0; k < 3; ++k)
    {
      const double h = (corner >> k) & 1 ? node.Half[k] : -node.Half[k];
      for (int j = 0; j < 3; ++j)
      {
        p[j] += h * node.Axes[k][j];
      }
    }
    corners[corner] = p;
  }
}

double WallLocator::LowerBound2(const Node& node, const Eigen::Vector3d& x)
{
  double box2 = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const double e = std::max(0.0, std::max(node.Lower[k] - x[k], x[k] - node.Upper[k]));
    box2 += e * e;
  }
  const double d[3] = { x[0] - node.Center[0], x[1] - node.Center[1], x[2] - node.Center[2] };
  double outside2 = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const double q = node.Axes[k][0] * d[0] + node.Axes[k][1] * d[1] + node.Axes[k][2] * d[2];
    const double e = std::max(0.0, std::abs(q) - node.Half[k]);
    outside2 += e * e;
  }
  // The stored axes are orthonormal to float precision: shrink the bound to stay below it.
  return std::max(box2, outside2 * (1.0 - 1e-5));
}

WallPoint WallLocator::FindClosestPoint(
  const Eigen::Vector3d& x, double relativeTolerance, double exactWithin) const
{
  WallPoint result;
  double best2 = std::numeric_limits<double>::infinity();
  // A node is opened only when it could hold a point nearer than max(exactWithin,
  // best / (1 + tolerance)): with tolerance 0 the search is exact, and a node that could hold
  // a point nearer than exactWithin is always opened.
  const double shrink2 = 1.0 / ((1.0 + relativeTolerance) * (1.0 + relativeTolerance));
  const double exact2 = exactWithin * exactWithin;
  double limit2 = best2;
  std::uint32_t bestTriangle = 0;
  std::pair<std::uint32_t, double> stack[StackSize];
  int top = 0;
  stack[top++] = { 0, LowerBound2(this->Nodes[0], x) };
  while (top > 0)
  {
    const auto [index, bound2] = stack[--top];
    if (bound2 >= limit2)
    {
      continue;
    }
    const Node& node = this->Nodes[index];
    if (node.Count > 0)
    {
      for (std::uint32_t i = node.Offset; i < node.Offset + node.Count; ++i)
      {
        const auto& t = this->Triangles[i];
        const Eigen::Vector3d p =
          ClosestOnTriangle(x, this->Points[t[0]], this->Points[t[1]], this->Points[t[2]]);
        const double d2 = (p - x).squaredNorm();
        if (d2 < best2)
        {
          best2 = d2;
          limit2 = std::max(d2 * shrink2, std::min(d2, exact2));
          bestTriangle = i;
          result.Point = p;
        }
      }
      continue;
    }
    // Visit the nearer child first: its triangles tighten the bound that prunes the other.
    std::pair<std::uint32_t, double> near = { index + 1, LowerBound2(this->Nodes[index + 1], x) };
    std::pair<std::uint32_t, double> far = { node.Offset,
      LowerBound2(this->Nodes[node.Offset], x) };
    if (far.second < near.second)
    {
      std::swap(near, far);
    }
    if (far.second < limit2 && top < StackSize)
    {
      stack[top++] = far;
    }
    if (near.second < limit2 && top < StackSize)
    {
      stack[top++] = near;
    }
  }
  const auto& t = this->Triangles[bestTriangle];
  const Eigen::Vector3d normal =
    (this->Points[t[1]] - this->Points[t[0]]).cross(this->Points[t[2]] - this->Points[t[0]]);
  const double length = normal.norm();
  result.Normal = length > 0.0 ? Eigen::Vector3d(normal / length) : Eigen::Vector3d::Zero();
  result.Distance = std::sqrt(best2);
  result.Triangle = this->TriangleIds[bestTriangle];
  return result;
}

bool WallLocator::SegmentHitsBox(
  const Node& node, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tMax)
{
  // Slab test in the box's frame, with a margin for the float axes.
  double t0 = 0.0;
  double t1 = tMax;
  const Eigen::Vector3d d =
    origin - Eigen::Vector3d(node.Center[0], node.Center[1], node.Center[2]);
  for (int k = 0; k < 3; ++k)
  {
    const Eigen::Vector3d axis(node.Axes[k][0], node.Axes[k][1], node.Axes[k][2]);
    const double o = axis.dot(d);
    const double v = axis.dot(direction);
    const double h = node.Half[k] * (1.0 + 1e-5) + 1e-9;
    if (v == 0.0)
    {
      if (std::abs(o) > h)
      {
        return false;
      }
      continue;
    }
    double a = (-h - o) / v;
    double b = (h - o) / v;
    if (a > b)
    {
      std::swap(a, b);
    }
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1)
    {
      return false;
    }
  }
  return true;
}

bool WallLocator::IntersectSegment(
  const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length, double& t) const
{
  return this->Intersect(origin, direction, length, false, t);
}

bool WallLocator::HitsSegment(
  const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const
{
  double t = 0.0;
  return this->Intersect(origin, direction, length, true, t);
}

bool WallLocator::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
  double length, bool anyHit, double& t) const
{
  double best = length;
  bool hit = false;
  // The axis-aligned box first: a cheap slab test that rejects most nodes before the oriented
  // box's.
  Eigen::Vector3d inverse;
  for (int k = 0; k < 3; ++k)
  {
    inverse[k] = direction[k] != 0.0 ? 1.0 / direction[k] : 0.0;
  }
  const auto hitsBounds = [&](const Node& node)
  {
    double t0 = 0.0;
    double t1 = best;
    for (int k = 0; k < 3; ++k)
    {
      if (direction[k] == 0.0)
      {
        if (origin[k] < node.Lower[k] || origin[k] > node.Upper[k])
        {
          return false;
        }
        continue;
      }
      double a = (node.Lower[k] - origin[k]) * inverse[k];
      double b = (node.Upper[k] - origin[k]) * inverse[k];
      if (a > b)
      {
        std::swap(a, b);
      }
      // A relative margin for the rounding of the slab distances.
      const double margin = 1e-9 * (std::abs(a) + std::abs(b)) + 1e-12;
      t0 = std::max(t0, a - margin);
      t1 = std::min(t1, b + margin);
      if (t0 > t1)
      {
        return false;
      }
    }
    return true;
  };
  std::uint32_t stack[StackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0)
  {
    const Node& node = this->Nodes[stack[--top]];
    const std::uint32_t index = static_cast<std::uint32_t>(&node - this->Nodes.data());
    if (!hitsBounds(node) || !SegmentHitsBox(node, origin, direction, best))
    {
      continue;
    }
    if (node.Count == 0)
    {
      if (top + 2 <= StackSize)
      {
        // The child nearer the origin along the segment is visited first: it holds the first
        // hit more often, which shortens the segment (or ends an any-hit search) sooner.
        const Node& first = this->Nodes[index + 1];
        const Node& second = this->Nodes[node.Offset];
        double along = 0.0;
        for (int k = 0; k < 3; ++k)
        {
          along += direction[k] *
            ((second.Lower[k] + second.Upper[k]) - (first.Lower[k] + first.Upper[k]));
        }
        const bool firstNearer = along >= 0.0;
        stack[top++] = firstNearer ? node.Offset : index + 1;
        stack[top++] = firstNearer ? index + 1 : node.Offset;
      }
      continue;
    }
    for (std::uint32_t i = node.Offset; i < node.Offset + node.Count; ++i)
    {
      // Moeller-Trumbore ray-triangle intersection.
      const auto& tri = this->Triangles[i];
      const Eigen::Vector3d& a = this->Points[tri[0]];
      const Eigen::Vector3d e1 = this->Points[tri[1]] - a;
      const Eigen::Vector3d e2 = this->Points[tri[2]] - a;
      const Eigen::Vector3d p = direction.cross(e2);
      const double determinant = e1.dot(p);
      if (std::abs(determinant) < 1e-300)
      {
        continue;
      }
      const Eigen::Vector3d s = origin - a;
      const double u = s.dot(p) / determinant;
      if (u < 0.0 || u > 1.0)
      {
        continue;
      }
      const Eigen::Vector3d q = s.cross(e1);
      const double v = direction.dot(q) / determinant;
      if (v < 0.0 || u + v > 1.0)
      {
        continue;
      }
      const double hitT = e2.dot(q) / determinant;
      if (hitT > 0.0 && hitT <= best)
      {
        best = hitT;
        hit = true;
        if (anyHit)
        {
          t = best;
          return true;
        }
      }
    }
  }
  if (hit)
  {
    t = best;
  }
  return hit;
}

size_t WallLocator::GetMemorySize() const
{
  return this->Points.size() * sizeof(Eigen::Vector3d) +
    this->Triangles.size() * sizeof(this->Triangles[0]) +
    this->TriangleIds.size() * sizeof(std::uint32_t) + this->Nodes.size() * sizeof(Node);
}

} // namespace rendering
} // namespace lumen
