#include "lumenSlicing.h"

#include "lumenDualGraph.h"
#include "lumenError.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace lumen
{
namespace path
{

namespace
{
std::uint32_t SpreadBits(std::uint32_t x)
{
  // 10 bits -> every third bit of 30.
  x &= 0x3ff;
  x = (x | x << 16) & 0x030000ff;
  x = (x | x << 8) & 0x0300f00f;
  x = (x | x << 4) & 0x030c30c3;
  x = (x | x << 2) & 0x09249249;
  return x;
}

/// Stable LSD radix sort of (30-bit Morton key << 32 | triangle) values by their key, in three
/// passes of 10 bits: linear in the number of triangles, where a comparison sort of millions of
/// triangles dominated the index build.
void RadixSortByKey(std::vector<std::uint64_t>& values, const Progress& progress)
{
  progress.Report(0.0);
  std::vector<std::uint64_t> scratch(values.size());
  constexpr int Bits = 10;
  constexpr size_t Buckets = size_t(1) << Bits;
  constexpr size_t reportEvery = size_t(1) << 18;
  const double n = static_cast<double>(values.size());
  for (int pass = 0; pass < 3; ++pass)
  {
    const int shift = 32 + pass * Bits;
    size_t count[Buckets] = {};
    for (size_t i = 0; i < values.size(); ++i)
    {
      if (i % reportEvery == 0)
      {
        progress.Report((pass + 0.5 * i / n) / 3.0);
      }
      ++count[(values[i] >> shift) & (Buckets - 1)];
    }
    size_t offset = 0;
    for (size_t& c : count)
    {
      const size_t n = c;
      c = offset;
      offset += n;
    }
    for (size_t i = 0; i < values.size(); ++i)
    {
      if (i % reportEvery == 0)
      {
        progress.Report((pass + 0.5 + 0.5 * i / n) / 3.0);
      }
      const std::uint64_t v = values[i];
      scratch[count[(v >> shift) & (Buckets - 1)]++] = v;
    }
    values.swap(scratch);
  }
}

std::uint64_t EdgeKey(int a, int b)
{
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return lo << 32 | hi;
}

void PlaneBasis(const Eigen::Vector3d& normal, Eigen::Vector3d& u, Eigen::Vector3d& v)
{
  Eigen::Index axis = 0;
  normal.cwiseAbs().minCoeff(&axis);
  u = Eigen::Vector3d::Unit(axis).cross(normal).normalized();
  v = normal.cross(u);
}
} // namespace

void LoopProperties(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal,
  Eigen::Vector3d& centroid, double& area, double& perimeter)
{
  const size_t n = points.size();
  centroid.setZero();
  area = 0.0;
  perimeter = 0.0;
  if (n == 0)
  {
    return;
  }
  const Eigen::Vector3d& p0 = points[0];
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector3d& a = points[i];
    const Eigen::Vector3d& b = i + 1 < n ? points[i + 1] : p0;
    perimeter += (b - a).norm();
    mean += a;
    // Fan triangle (p0, a, b): signed area along the normal.
    const double triangleArea = 0.5 * (a - p0).cross(b - p0).dot(normal);
    area += triangleArea;
    weighted += triangleArea * (p0 + a + b) / 3.0;
  }
  mean /= static_cast<double>(n);
  if (std::abs(area) > 1e-12 * std::max(1.0, perimeter * perimeter))
  {
    centroid = weighted / area;
  }
  else
  {
    centroid = mean;
  }
  area = std::abs(area);
}

bool LoopContains(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal,
  const Eigen::Vector3d& point)
{
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  PlaneBasis(normal, u, v);
  const double px = point.dot(u);
  const double py = point.dot(v);
  bool inside = false;
  const size_t n = points.size();
  if (n == 0)
  {
    return false;
  }
  // Each point is projected once; the one before it is carried.
  double xj = points[n - 1].dot(u);
  double yj = points[n - 1].dot(v);
  for (size_t i = 0; i < n; ++i)
  {
    const double xi = points[i].dot(u);
    const double yi = points[i].dot(v);
    if ((yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi)
    {
      inside = !inside;
    }
    xj = xi;
    yj = yi;
  }
  return inside;
}

void PrincipalAxis(
  const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& mean, Eigen::Vector3d& axis)
{
  mean.setZero();
  axis = Eigen::Vector3d::UnitZ();
  if (points.empty())
  {
    return;
  }
  for (const auto& p : points)
  {
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points)
  {
    const Eigen::Vector3d d = p - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  axis = solver.eigenvectors().col(2).normalized();
}

MeshSliceIndex::MeshSliceIndex(std::vector<double> points,
  std::vector<std::array<int, 3>> triangles, bool hierarchy, const Progress& progress)
  : Points(std::move(points))
{
  // Every 2^18 triangles (a few milliseconds of work) the loops below report.
  constexpr size_t reportEvery = size_t(1) << 18;
  const size_t count = triangles.size();
  if (count == 0)
  {
    return;
  }
  const auto vertex = [this](int id)
  {
    return Eigen::Vector3d(this->Points[3 * static_cast<size_t>(id)],
      this->Points[3 * static_cast<size_t>(id) + 1], this->Points[3 * static_cast<size_t>(id) + 2]);
  };
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d high = -low;
  for (size_t i = 0; i + 2 < this->Points.size(); i += 3)
  {
    if (i % (3 * reportEvery) == 0)
    {
      progress.Report(0.1 * i / this->Points.size());
    }
    const Eigen::Vector3d p(this->Points[i], this->Points[i + 1], this->Points[i + 2]);
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  this->Diagonal = (high - low).norm();
  if (!hierarchy)
  {
    this->Triangles = std::move(triangles);
    return;
  }
  const Eigen::Vector3d extent = (high - low).cwiseMax(1e-12);

  // Sort the triangles along a Morton curve of their centroids (10 bits per axis, cells of a
  // thousandth of the mesh's extent).
  std::vector<std::uint64_t> keys(count);
  for (size_t t = 0; t < count; ++t)
  {
    if (t % reportEvery == 0)
    {
      progress.Report(0.1 + 0.3 * t / count);
    }
    const auto& tri = triangles[t];
    const Eigen::Vector3d c = (vertex(tri[0]) + vertex(tri[1]) + vertex(tri[2])) / 3.0;
    const Eigen::Vector3d q = ((c - low).cwiseQuotient(extent) * 1023.0).cwiseMax(0.0);
    const std::uint64_t morton = SpreadBits(static_cast<std::uint32_t>(q.x())) |
      static_cast<std::uint64_t>(SpreadBits(static_cast<std::uint32_t>(q.y()))) << 1 |
      static_cast<std::uint64_t>(SpreadBits(static_cast<std::uint32_t>(q.z()))) << 2;
    keys[t] = morton << 32 | static_cast<std::uint64_t>(t);
  }
  RadixSortByKey(keys, progress.Sub(0.4, 0.6));
  this->Triangles.reserve(count);
  for (size_t t = 0; t < count; ++t)
  {
    if (t % reportEvery == 0)
    {
      progress.Report(0.6 + 0.1 * t / count);
    }
    this->Triangles.push_back(triangles[static_cast<size_t>(keys[t] & 0xffffffffULL)]);
  }

  // Leaves of LeafSize consecutive triangles, then pairs of nodes up to one root. Boxes are
  // padded so float rounding never shrinks them.
  const float pad = static_cast<float>(1e-6 * this->Diagonal + 1e-9);
  const size_t leaves = (count + LeafSize - 1) / LeafSize;
  this->LevelOffsets.push_back(0);
  this->Nodes.resize(leaves);
  for (size_t leaf = 0; leaf < leaves; ++leaf)
  {
    if ((leaf * LeafSize) % reportEvery == 0)
    {
      progress.Report(0.7 + 0.2 * leaf / leaves);
    }
    Box box{ { std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
               std::numeric_limits<float>::max() },
      { -std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
        -std::numeric_limits<float>::max() } };
    const size_t end = std::min(count, (leaf + 1) * LeafSize);
    for (size_t t = leaf * LeafSize; t < end; ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const double* p = &this->Points[3 * static_cast<size_t>(this->Triangles[t][k])];
        for (int a = 0; a < 3; ++a)
        {
          box.Min[a] = std::min(box.Min[a], static_cast<float>(p[a]) - pad);
          box.Max[a] = std::max(box.Max[a], static_cast<float>(p[a]) + pad);
        }
      }
    }
    this->Nodes[leaf] = box;
  }
  size_t levelSize = leaves;
  while (levelSize > 1)
  {
    progress.Report(0.9 + 0.1 * (1.0 - static_cast<double>(levelSize) / leaves));
    const size_t begin = this->LevelOffsets.back();
    const size_t parents = (levelSize + 1) / 2;
    this->LevelOffsets.push_back(this->Nodes.size());
    for (size_t i = 0; i < parents; ++i)
    {
      Box box = this->Nodes[begin + 2 * i];
      if (2 * i + 1 < levelSize)
      {
        const Box& other = this->Nodes[begin + 2 * i + 1];
        for (int a = 0; a < 3; ++a)
        {
          box.Min[a] = std::min(box.Min[a], other.Min[a]);
          box.Max[a] = std::max(box.Max[a], other.Max[a]);
        }
      }
      this->Nodes.push_back(box);
    }
    levelSize = parents;
  }
}

void MeshSliceIndex::CutTriangle(int triangle, const Eigen::Vector3d& origin,
  const Eigen::Vector3d& normal, std::vector<Segment>& segments) const
{
  const auto& tri = this->Triangles[static_cast<size_t>(triangle)];
  Eigen::Vector3d p[3];
  double s[3];
  int above = 0;
  for (int k = 0; k < 3; ++k)
  {
    const double* x = &this->Points[3 * static_cast<size_t>(tri[k])];
    p[k] = Eigen::Vector3d(x[0], x[1], x[2]);
    s[k] = normal.dot(p[k] - origin);
    above += s[k] >= 0.0;
  }
  if (above == 0 || above == 3)
  {
    return;
  }
  Segment segment;
  int found = 0;
  for (int k = 0; k < 3 && found < 2; ++k)
  {
    const int a = k;
    const int b = (k + 1) % 3;
    if ((s[a] >= 0.0) != (s[b] >= 0.0))
    {
      // Interpolate from the lower vertex id so both triangles of an edge get the same point.
      const bool ordered = tri[a] < tri[b];
      const int lo = ordered ? a : b;
      const int hi = ordered ? b : a;
      const double t = s[lo] / (s[lo] - s[hi]);
      segment.Edge[found] = EdgeKey(tri[a], tri[b]);
      segment.Point[found] = p[lo] + t * (p[hi] - p[lo]);
      ++found;
    }
  }
  const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
  const double length = n.norm();
  segment.Normal = length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
  segment.Triangle = triangle;
  segments.push_back(segment);
}

PlaneCut MeshSliceIndex::Cut(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
  const Eigen::Vector3d& ballCenter, double ballRadius) const
{
  PlaneCut result;
  if (this->Triangles.empty())
  {
    return result;
  }
  std::vector<Segment> segments;
  const double radius2 = ballRadius * ballRadius;
  const bool useBall = ballRadius > 0.0;
  const int top = static_cast<int>(this->LevelOffsets.size()) - 1;
  std::vector<std::pair<int, size_t>> stack;
  stack.reserve(256);
  if (this->Nodes.empty())
  {
    // No hierarchy: every triangle.
    for (size_t t = 0; t < this->Triangles.size(); ++t)
    {
      this->CutTriangle(static_cast<int>(t), origin, normal, segments);
    }
  }
  else
  {
    stack.emplace_back(top, 0);
  }
  while (!stack.empty())
  {
    const auto [level, index] = stack.back();
    stack.pop_back();
    const Box& box = this->Nodes[this->LevelOffsets[static_cast<size_t>(level)] + index];
    double centre = 0.0;
    double reach = 0.0;
    double distance2 = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      const double c = 0.5 * (static_cast<double>(box.Min[a]) + box.Max[a]);
      const double e = 0.5 * (static_cast<double>(box.Max[a]) - box.Min[a]);
      centre += normal[a] * (c - origin[a]);
      reach += std::abs(normal[a]) * e;
      const double outside = std::max(0.0, std::abs(ballCenter[a] - c) - e);
      distance2 += outside * outside;
    }
    if (std::abs(centre) > reach || (useBall && distance2 > radius2))
    {
      continue;
    }
    if (level == 0)
    {
      const size_t end = std::min(this->Triangles.size(), (index + 1) * LeafSize);
      for (size_t t = index * LeafSize; t < end; ++t)
      {
        this->CutTriangle(static_cast<int>(t), origin, normal, segments);
      }
      continue;
    }
    const size_t childLevelSize = this->LevelOffsets[static_cast<size_t>(level)] -
      this->LevelOffsets[static_cast<size_t>(level - 1)];
    for (size_t child = 2 * index; child < std::min(2 * index + 2, childLevelSize); ++child)
    {
      stack.emplace_back(level - 1, child);
    }
  }
  result.Triangles = static_cast<int>(segments.size());
  if (segments.empty())
  {
    return result;
  }

  // Chain segments through the edges they share: each edge key appears once per segment end.
  std::vector<std::pair<std::uint64_t, int>> ends;
  ends.reserve(2 * segments.size());
  for (size_t i = 0; i < segments.size(); ++i)
  {
    ends.emplace_back(segments[i].Edge[0], static_cast<int>(2 * i));
    ends.emplace_back(segments[i].Edge[1], static_cast<int>(2 * i + 1));
  }
  std::sort(ends.begin(), ends.end());
  std::vector<int> link(ends.size(), -1);
  for (size_t i = 0; i < ends.size();)
  {
    size_t j = i + 1;
    while (j < ends.size() && ends[j].first == ends[i].first)
    {
      ++j;
    }
    if (j - i == 2)
    {
      link[static_cast<size_t>(ends[i].second)] = ends[i + 1].second;
      link[static_cast<size_t>(ends[i + 1].second)] = ends[i].second;
    }
    else if (j - i > 2)
    {
      ++result.NonManifoldEdges;
    }
    i = j;
  }
  std::vector<char> visited(segments.size(), 0);
  for (size_t s = 0; s < segments.size(); ++s)
  {
    if (visited[s])
    {
      continue;
    }
    visited[s] = 1;
    ContourLoop loop;
    const auto addWall = [&loop, &segments](size_t segment)
    {
      const Segment& g = segments[segment];
      loop.WallTensor += (g.Point[1] - g.Point[0]).norm() * g.Normal * g.Normal.transpose();
      loop.Triangles.push_back(g.Triangle);
    };
    addWall(s);
    loop.Points.push_back(segments[s].Point[0]);
    loop.Points.push_back(segments[s].Point[1]);
    // Forward from end 1.
    int current = static_cast<int>(2 * s + 1);
    bool closed = false;
    while (true)
    {
      const int next = link[static_cast<size_t>(current)];
      if (next < 0)
      {
        break;
      }
      const size_t segment = static_cast<size_t>(next / 2);
      if (segment == s)
      {
        closed = true;
        break;
      }
      if (visited[segment])
      {
        break;
      }
      visited[segment] = 1;
      addWall(segment);
      const int other = next % 2 == 0 ? 1 : 0;
      loop.Points.push_back(segments[segment].Point[other]);
      current = static_cast<int>(2 * segment) + other;
    }
    if (closed)
    {
      loop.Points.pop_back(); // the last point repeats the first
    }
    else
    {
      // Backward from end 0 to collect the rest of the open chain.
      std::vector<Eigen::Vector3d> before;
      current = static_cast<int>(2 * s);
      while (true)
      {
        const int next = link[static_cast<size_t>(current)];
        if (next < 0)
        {
          break;
        }
        const size_t segment = static_cast<size_t>(next / 2);
        if (visited[segment])
        {
          break;
        }
        visited[segment] = 1;
        addWall(segment);
        const int other = next % 2 == 0 ? 1 : 0;
        before.push_back(segments[segment].Point[other]);
        current = static_cast<int>(2 * segment) + other;
      }
      loop.Points.insert(loop.Points.begin(), before.rbegin(), before.rend());
    }
    loop.Closed = closed && loop.Points.size() >= 3;
    if (loop.Closed)
    {
      LoopProperties(loop.Points, normal, loop.Centroid, loop.Area, loop.Perimeter);
    }
    else
    {
      for (size_t i = 0; i + 1 < loop.Points.size(); ++i)
      {
        loop.Perimeter += (loop.Points[i + 1] - loop.Points[i]).norm();
        loop.Centroid += loop.Points[i];
      }
      loop.Centroid =
        (loop.Centroid + loop.Points.back()) / static_cast<double>(loop.Points.size());
    }
    result.Loops.push_back(std::move(loop));
  }
  return result;
}

void MeshSliceIndex::BuildAdjacency(const Progress& progress)
{
  // Lumen::Mesh's dual graph takes 64-bit vertex ids.
  std::vector<vtkIdType> connectivity;
  connectivity.reserve(3 * this->Triangles.size());
  for (size_t i = 0; i < this->Triangles.size(); ++i)
  {
    if (i % (1 << 18) == 0)
    {
      progress.Sub(0.0, 0.2).Report(static_cast<double>(i) / this->Triangles.size());
    }
    const auto& t = this->Triangles[i];
    connectivity.insert(connectivity.end(), t.begin(), t.end());
  }
  lumen::mesh::TriangleMesh mesh;
  mesh.Connectivity = connectivity.data();
  mesh.NumberOfTriangles = static_cast<vtkIdType>(this->Triangles.size());
  mesh.NumberOfPoints = static_cast<vtkIdType>(this->Points.size() / 3);
  this->EdgeNeighbor = lumen::mesh::BuildDualGraph(mesh, progress.Sub(0.2, 1.0)).EdgeNeighbor;
}

std::vector<int> MeshSliceIndex::SeedsNear(const Eigen::Vector3d& point) const
{
  std::vector<int> seeds;
  int nearest = -1;
  double best = std::numeric_limits<double>::max();
  for (size_t i = 0; i + 2 < this->Points.size(); i += 3)
  {
    const double dx = this->Points[i] - point.x();
    const double dy = this->Points[i + 1] - point.y();
    const double dz = this->Points[i + 2] - point.z();
    const double d = dx * dx + dy * dy + dz * dz;
    if (d < best)
    {
      best = d;
      nearest = static_cast<int>(i / 3);
    }
  }
  for (size_t t = 0; t < this->Triangles.size() && nearest >= 0; ++t)
  {
    const auto& tri = this->Triangles[t];
    if (tri[0] == nearest || tri[1] == nearest || tri[2] == nearest)
    {
      seeds.push_back(static_cast<int>(t));
    }
  }
  return seeds;
}

bool MeshSliceIndex::Trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
  const std::vector<int>& seeds, ContourLoop& loop) const
{
  loop = ContourLoop();
  if (this->EdgeNeighbor.empty() || seeds.empty())
  {
    return false;
  }
  const auto vertex = [this](int id)
  {
    const double* x = &this->Points[3 * static_cast<size_t>(id)];
    return Eigen::Vector3d(x[0], x[1], x[2]);
  };
  const auto side = [&](int id) { return normal.dot(vertex(id) - origin) >= 0.0; };
  const auto crossed = [&](int t)
  {
    const auto& tri = this->Triangles[static_cast<size_t>(t)];
    const bool a = side(tri[0]);
    return a != side(tri[1]) || a != side(tri[2]);
  };
  const auto height = [&](int t)
  {
    const auto& tri = this->Triangles[static_cast<size_t>(t)];
    return std::abs(normal.dot((vertex(tri[0]) + vertex(tri[1]) + vertex(tri[2])) / 3.0 - origin));
  };

  // A crossed triangle: a few seeds spread over the old loop, each walking downhill in its
  // distance to the plane through edge neighbours.
  constexpr int Seeds = 8;
  constexpr int Steps = 4096;
  int start = -1;
  for (int k = 0; k < Seeds && start < 0; ++k)
  {
    int t = seeds[static_cast<size_t>(k) * seeds.size() / Seeds];
    double h = height(t);
    for (int step = 0; step < Steps; ++step)
    {
      if (crossed(t))
      {
        start = t;
        break;
      }
      int best = -1;
      double bestHeight = h;
      for (int e = 0; e < 3; ++e)
      {
        const int u = this->EdgeNeighbor[3 * static_cast<size_t>(t) + static_cast<size_t>(e)];
        if (u >= 0)
        {
          const double hu = height(u);
          if (hu < bestHeight)
          {
            best = u;
            bestHeight = hu;
          }
        }
      }
      if (best < 0)
      {
        break; // a local minimum off the plane
      }
      t = best;
      h = bestHeight;
    }
  }
  if (start < 0)
  {
    return false;
  }

  // Around the contour: enter each triangle through one crossed edge, leave through the other.
  // The exit edge's two vertices (with their positions and signed distances) are carried to the
  // next triangle, whose only new vertex is the one opposite that edge: one distance per step.
  const auto distance = [&](const Eigen::Vector3d& p) { return normal.dot(p - origin); };
  const auto edgePoint =
    [](int a, const Eigen::Vector3d& pa, double sa, int b, const Eigen::Vector3d& pb, double sb)
  {
    // From the lower vertex id, as CutTriangle does, so both paths give the same points.
    if (a > b)
    {
      return Eigen::Vector3d(pb + sb / (sb - sa) * (pa - pb));
    }
    return Eigen::Vector3d(pa + sa / (sa - sb) * (pb - pa));
  };
  loop.Points.reserve(seeds.size() + 16);
  loop.Triangles.reserve(seeds.size() + 16);
  // The wall tensor's six distinct sums, kept in registers over the walk.
  struct
  {
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    void Add(const Eigen::Vector3d& n, double w)
    {
      xx += w * n.x() * n.x();
      xy += w * n.x() * n.y();
      xz += w * n.x() * n.z();
      yy += w * n.y() * n.y();
      yz += w * n.y() * n.z();
      zz += w * n.z() * n.z();
    }
  } wall;
  // The start triangle: its two crossed edges, the first entered, the second left.
  int exit = -1;
  int u = 0; // the exit edge's vertices
  int v = 0;
  Eigen::Vector3d pu;
  Eigen::Vector3d pv;
  double du = 0.0;
  double dv = 0.0;
  {
    const auto& tri = this->Triangles[static_cast<size_t>(start)];
    const Eigen::Vector3d p[3] = { vertex(tri[0]), vertex(tri[1]), vertex(tri[2]) };
    const double d[3] = { distance(p[0]), distance(p[1]), distance(p[2]) };
    int entry = -1;
    for (int e = 0; e < 3; ++e)
    {
      const int f = e == 2 ? 0 : e + 1;
      if ((d[e] >= 0.0) != (d[f] >= 0.0))
      {
        if (entry < 0)
        {
          entry = e;
        }
        else
        {
          exit = e;
        }
      }
    }
    const int f = entry == 2 ? 0 : entry + 1;
    loop.Points.push_back(edgePoint(tri[entry], p[entry], d[entry], tri[f], p[f], d[f]));
    const int g = exit == 2 ? 0 : exit + 1;
    u = tri[exit];
    v = tri[g];
    pu = p[exit];
    pv = p[g];
    du = d[exit];
    dv = d[g];
    // The wall tensor needs the start triangle's normal; later ones come from the carried edge.
    const int o = 3 - exit - g; // the vertex off the exit edge
    const Eigen::Vector3d n = (pv - pu).cross(p[o] - pu);
    const double nn = n.squaredNorm();
    const Eigen::Vector3d point = edgePoint(u, pu, du, v, pv, dv);
    if (nn > 0.0)
    {
      wall.Add(n, (point - loop.Points.back()).norm() / nn);
    }
    loop.Triangles.push_back(start);
    loop.Points.push_back(point);
  }
  int t = start;
  const size_t limit = this->Triangles.size();
  while (true)
  {
    const int next = this->EdgeNeighbor[3 * static_cast<size_t>(t) + static_cast<size_t>(exit)];
    if (next < 0 || loop.Triangles.size() > limit)
    {
      loop = ContourLoop();
      return false; // a hole or a non-manifold edge on the contour
    }
    if (next == start)
    {
      loop.Points.pop_back(); // the start triangle's entry point again
      break;
    }
    // On a large mesh each step waits for memory: the next triangle's vertex ids, then its new
    // vertex. Its neighbours (fetched a step ago) say where the step after this one can go: start
    // loading both candidates' vertex ids and neighbours now, so that step waits for one load only.
    {
      const std::int32_t* around = &this->EdgeNeighbor[3 * static_cast<size_t>(next)];
      for (int e = 0; e < 3; ++e)
      {
        const int c = around[e];
        if (c >= 0 && c != t)
        {
          __builtin_prefetch(&this->Triangles[static_cast<size_t>(c)]);
          __builtin_prefetch(&this->EdgeNeighbor[3 * static_cast<size_t>(c)]);
        }
      }
    }
    // The neighbour holds the edge (u, v); its third vertex w decides which side it leaves by.
    const auto& other = this->Triangles[static_cast<size_t>(next)];
    int k = 0;
    int shared = 0;
    for (int e = 0; e < 3; ++e)
    {
      if (other[e] == u || other[e] == v)
      {
        ++shared;
      }
      else
      {
        k = e;
      }
    }
    if (shared != 2)
    {
      loop = ContourLoop();
      return false;
    }
    const int w = other[k];
    const Eigen::Vector3d pw = vertex(w);
    const double dw = distance(pw);
    const Eigen::Vector3d n = (pv - pu).cross(pw - pu);
    // w and the vertex on its other side of the plane make the exit edge.
    if ((dw >= 0.0) != (du >= 0.0))
    {
      v = w;
      pv = pw;
      dv = dw;
    }
    else
    {
      u = w;
      pu = pw;
      du = dw;
    }
    // Edge k runs from w to other[k + 1], edge k - 1 from other[k - 1] to w.
    const int kNext = k == 2 ? 0 : k + 1;
    const int kept = u == w ? v : u;
    exit = other[kNext] == kept ? k : (k == 0 ? 2 : k - 1);
    const Eigen::Vector3d point = edgePoint(u, pu, du, v, pv, dv);
    const double nn = n.squaredNorm();
    if (nn > 0.0)
    {
      wall.Add(n, (point - loop.Points.back()).norm() / nn);
    }
    loop.Triangles.push_back(next);
    loop.Points.push_back(point);
    t = next;
  }
  loop.Closed = loop.Points.size() >= 3;
  if (!loop.Closed)
  {
    loop = ContourLoop();
    return false;
  }
  loop.WallTensor << wall.xx, wall.xy, wall.xz, wall.xy, wall.yy, wall.yz, wall.xz, wall.yz,
    wall.zz;
  LoopProperties(loop.Points, normal, loop.Centroid, loop.Area, loop.Perimeter);
  return true;
}

} // namespace path
} // namespace lumen
