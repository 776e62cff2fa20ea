#include "lumenRoute.h"

#include "lumenError.h"

#include <vtkImageData.h>
#include <vtkImageStencilToImage.h>
#include <vtkPolyData.h>
#include <vtkPolyDataToImageStencil.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace lumen
{
namespace path
{

namespace
{
constexpr float Infinity = std::numeric_limits<float>::max();

/// One line of the squared Euclidean distance transform (Felzenszwalb & Huttenlocher 2012):
/// f holds 0 at the outside, +inf inside (or a previous pass's squared distances).
void DistanceTransform1D(
  std::vector<float>& f, std::vector<float>& d, std::vector<int>& v, std::vector<float>& z)
{
  const int n = static_cast<int>(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -Infinity;
  z[1] = Infinity;
  for (int q = 1; q < n; ++q)
  {
    if (f[q] >= Infinity)
    {
      continue;
    }
    if (f[v[k]] >= Infinity)
    {
      v[k] = q;
      continue;
    }
    float s = 0.0f;
    while (true)
    {
      const int p = v[k];
      s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0f * (q - p));
      if (s <= z[k] && k > 0)
      {
        --k;
        continue;
      }
      break;
    }
    if (s <= z[k])
    {
      v[k] = q;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = Infinity;
  }
  if (f[v[0]] >= Infinity)
  {
    std::fill(d.begin(), d.end(), Infinity);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q)
  {
    while (z[k + 1] < q)
    {
      ++k;
    }
    const float dq = static_cast<float>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}
} // namespace

LumenRouteGraph::LumenRouteGraph(
  vtkPolyData* surface, const RouteOptions& options, const Progress& progress)
{
  if (!surface || surface->GetNumberOfPolys() == 0)
  {
    throw lumen::Error("route: the lumen surface has no triangles");
  }
  double bounds[6];
  surface->GetBounds(bounds);
  const Eigen::Vector3d low(bounds[0], bounds[2], bounds[4]);
  const Eigen::Vector3d high(bounds[1], bounds[3], bounds[5]);
  const Eigen::Vector3d extent = (high - low).cwiseMax(1e-6);
  this->Spacing = options.VoxelSize > 0.0
    ? options.VoxelSize
    : std::max(options.MinimumVoxelSize, std::cbrt(extent.prod() / options.MaximumVoxels));
  this->Origin = low - Eigen::Vector3d::Constant(2.0 * this->Spacing);
  for (int a = 0; a < 3; ++a)
  {
    this->Dimensions[a] = static_cast<int>(std::ceil(extent[a] / this->Spacing)) + 5;
  }
  progress.Report(0.0);
  const std::int64_t count =
    std::int64_t(this->Dimensions[0]) * this->Dimensions[1] * this->Dimensions[2];
  const std::int64_t slice = std::int64_t(this->Dimensions[0]) * this->Dimensions[1];
  this->IdOf.assign(static_cast<size_t>(count), -1);
  std::vector<float> squared(static_cast<size_t>(count), 0.0f);
  // Rasterised a slab of slices at a time, so progress (and a cancel) is seen between slabs.
  vtkNew<vtkPolyDataToImageStencil> stencil;
  stencil->SetInputData(surface);
  stencil->SetOutputOrigin(this->Origin.data());
  stencil->SetOutputSpacing(this->Spacing, this->Spacing, this->Spacing);
  vtkNew<vtkImageStencilToImage> image;
  image->SetInputConnection(stencil->GetOutputPort());
  image->SetInsideValue(1);
  image->SetOutsideValue(0);
  image->SetOutputScalarTypeToUnsignedChar();
  constexpr int Slab = 4;
  for (int k0 = 0; k0 < this->Dimensions[2]; k0 += Slab)
  {
    progress.Report(0.5 * k0 / this->Dimensions[2]);
    const int k1 = std::min(this->Dimensions[2] - 1, k0 + Slab - 1);
    stencil->SetOutputWholeExtent(0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, k0, k1);
    image->Update();
    const auto* inside = static_cast<const unsigned char*>(image->GetOutput()->GetScalarPointer());
    for (std::int64_t local = 0; local < slice * (k1 - k0 + 1); ++local)
    {
      const std::int64_t g = k0 * slice + local;
      if (inside[local])
      {
        this->IdOf[static_cast<size_t>(g)] = static_cast<std::int32_t>(this->Voxels.size());
        this->Voxels.push_back(g);
        squared[static_cast<size_t>(g)] = Infinity;
      }
    }
  }
  if (this->Voxels.empty())
  {
    throw lumen::Error("route: the lumen surface encloses no voxel of " +
      std::to_string(this->Spacing) + " mm (is it closed?)");
  }
  // The separable transform, one axis after the other.
  const int maxDimension =
    *std::max_element(std::begin(this->Dimensions), std::end(this->Dimensions));
  std::vector<float> f(static_cast<size_t>(maxDimension));
  std::vector<float> d(f.size());
  std::vector<int> v(f.size());
  std::vector<float> z(f.size() + 1);
  const std::int64_t stride[3] = { 1, this->Dimensions[0],
    std::int64_t(this->Dimensions[0]) * this->Dimensions[1] };
  for (int axis = 0; axis < 3; ++axis)
  {
    progress.Report(0.5 + 0.15 * axis);
    const int n = this->Dimensions[axis];
    f.resize(static_cast<size_t>(n));
    d.resize(f.size());
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    for (int i = 0; i < this->Dimensions[a1]; ++i)
    {
      progress.Report(0.5 + 0.15 * (axis + static_cast<double>(i) / this->Dimensions[a1]));
      for (int j = 0; j < this->Dimensions[a2]; ++j)
      {
        const std::int64_t base = i * stride[a1] + j * stride[a2];
        for (int q = 0; q < n; ++q)
        {
          f[q] = squared[static_cast<size_t>(base + q * stride[axis])];
        }
        DistanceTransform1D(f, d, v, z);
        for (int q = 0; q < n; ++q)
        {
          squared[static_cast<size_t>(base + q * stride[axis])] = d[q];
        }
      }
    }
  }
  // A voxel next to the outside is about half a voxel from the wall.
  this->Distance.resize(this->Voxels.size());
  for (size_t id = 0; id < this->Voxels.size(); ++id)
  {
    const double voxels =
      std::sqrt(static_cast<double>(squared[static_cast<size_t>(this->Voxels[id])]));
    this->Distance[id] = static_cast<float>(std::max(0.5, voxels - 0.5) * this->Spacing);
  }
  progress.Report(1.0);
}

std::int64_t LumenRouteGraph::GridIndex(int i, int j, int k) const
{
  return i + std::int64_t(this->Dimensions[0]) * (j + std::int64_t(this->Dimensions[1]) * k);
}

Eigen::Vector3d LumenRouteGraph::VoxelCenter(int voxel) const
{
  const std::int64_t g = this->Voxels[static_cast<size_t>(voxel)];
  const std::int64_t nx = this->Dimensions[0];
  const std::int64_t ny = this->Dimensions[1];
  return this->Origin +
    this->Spacing * Eigen::Vector3d(double(g % nx), double((g / nx) % ny), double(g / (nx * ny)));
}

int LumenRouteGraph::NearestVoxel(const Eigen::Vector3d& point) const
{
  const Eigen::Vector3d x = (point - this->Origin) / this->Spacing;
  int c[3];
  for (int a = 0; a < 3; ++a)
  {
    c[a] = std::clamp(static_cast<int>(std::lround(x[a])), 0, this->Dimensions[a] - 1);
  }
  // Growing shells around the point's voxel; the nearest inside voxel in the first shell that has
  // one (good enough: the shells are cubes).
  const int largest = *std::max_element(std::begin(this->Dimensions), std::end(this->Dimensions));
  for (int r = 0; r < largest; ++r)
  {
    int best = -1;
    double bestDistance = std::numeric_limits<double>::max();
    for (int k = std::max(0, c[2] - r); k <= std::min(this->Dimensions[2] - 1, c[2] + r); ++k)
    {
      for (int j = std::max(0, c[1] - r); j <= std::min(this->Dimensions[1] - 1, c[1] + r); ++j)
      {
        for (int i = std::max(0, c[0] - r); i <= std::min(this->Dimensions[0] - 1, c[0] + r); ++i)
        {
          if (std::max({ std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2]) }) != r)
          {
            continue;
          }
          const int id = this->IdOf[static_cast<size_t>(this->GridIndex(i, j, k))];
          if (id >= 0 && (this->VoxelCenter(id) - point).norm() < bestDistance)
          {
            bestDistance = (this->VoxelCenter(id) - point).norm();
            best = id;
          }
        }
      }
    }
    if (best >= 0)
    {
      return best;
    }
  }
  return -1;
}

double LumenRouteGraph::Radius(const Eigen::Vector3d& point) const
{
  const int id = this->NearestVoxel(point);
  return id >= 0 ? this->Distance[static_cast<size_t>(id)] : 0.0;
}

void LumenRouteGraph::Route(const Progress& progress)
{
  const size_t n = this->Voxels.size();
  this->Cost.assign(n, Infinity);
  this->Length.assign(n, Infinity);
  this->Parent.assign(n, -1);
  using Entry = std::pair<float, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  this->Cost[static_cast<size_t>(this->Root)] = 0.0f;
  this->Length[static_cast<size_t>(this->Root)] = 0.0f;
  queue.emplace(0.0f, this->Root);
  const std::int64_t nx = this->Dimensions[0];
  const std::int64_t ny = this->Dimensions[1];
  size_t settled = 0;
  while (!queue.empty())
  {
    const auto [cost, u] = queue.top();
    queue.pop();
    if (cost > this->Cost[static_cast<size_t>(u)])
    {
      continue;
    }
    if (++settled % 65536 == 0)
    {
      progress.Report(0.9 * settled / n);
    }
    const std::int64_t g = this->Voxels[static_cast<size_t>(u)];
    const int i = static_cast<int>(g % nx);
    const int j = static_cast<int>((g / nx) % ny);
    const int k = static_cast<int>(g / (nx * ny));
    for (int dk = -1; dk <= 1; ++dk)
    {
      for (int dj = -1; dj <= 1; ++dj)
      {
        for (int di = -1; di <= 1; ++di)
        {
          const int a = i + di;
          const int b = j + dj;
          const int c = k + dk;
          if ((di == 0 && dj == 0 && dk == 0) || a < 0 || b < 0 || c < 0 ||
            a >= this->Dimensions[0] || b >= this->Dimensions[1] || c >= this->Dimensions[2])
          {
            continue;
          }
          const int w = this->IdOf[static_cast<size_t>(this->GridIndex(a, b, c))];
          if (w < 0)
          {
            continue;
          }
          const double step = this->Spacing * std::sqrt(double(di * di + dj * dj + dk * dk));
          const double r = this->Distance[static_cast<size_t>(w)];
          // Dear near the wall: the route keeps to the middle of each branch.
          const float next = cost + static_cast<float>(step * (1.0 / (r * r) + 1e-4));
          if (next < this->Cost[static_cast<size_t>(w)])
          {
            this->Cost[static_cast<size_t>(w)] = next;
            this->Length[static_cast<size_t>(w)] =
              this->Length[static_cast<size_t>(u)] + static_cast<float>(step);
            this->Parent[static_cast<size_t>(w)] = u;
            queue.emplace(next, w);
          }
        }
      }
    }
  }
  progress.Report(0.9);
}

void LumenRouteGraph::MarkNear(int voxel, double radius, std::vector<std::uint8_t>& near) const
{
  const std::int64_t g = this->Voxels[static_cast<size_t>(voxel)];
  const std::int64_t nx = this->Dimensions[0];
  const std::int64_t ny = this->Dimensions[1];
  const int c[3] = { static_cast<int>(g % nx), static_cast<int>((g / nx) % ny),
    static_cast<int>(g / (nx * ny)) };
  const int r = static_cast<int>(std::ceil(radius / this->Spacing));
  const double r2 = (radius / this->Spacing) * (radius / this->Spacing);
  for (int k = std::max(0, c[2] - r); k <= std::min(this->Dimensions[2] - 1, c[2] + r); ++k)
  {
    for (int j = std::max(0, c[1] - r); j <= std::min(this->Dimensions[1] - 1, c[1] + r); ++j)
    {
      for (int i = std::max(0, c[0] - r); i <= std::min(this->Dimensions[0] - 1, c[0] + r); ++i)
      {
        const double d2 = double(i - c[0]) * (i - c[0]) + double(j - c[1]) * (j - c[1]) +
          double(k - c[2]) * (k - c[2]);
        const int id = this->IdOf[static_cast<size_t>(this->GridIndex(i, j, k))];
        if (d2 <= r2 && id >= 0)
        {
          near[static_cast<size_t>(id)] = 1;
        }
      }
    }
  }
}

void LumenRouteGraph::FindTips(const Progress& progress)
{
  this->Tips.clear();
  const size_t n = this->Voxels.size();
  std::vector<std::int32_t> order;
  for (size_t id = 0; id < n; ++id)
  {
    if (this->Length[id] < Infinity)
    {
      order.push_back(static_cast<std::int32_t>(id));
    }
  }
  std::sort(order.begin(), order.end(),
    [this](std::int32_t a, std::int32_t b)
    { return this->Length[static_cast<size_t>(a)] > this->Length[static_cast<size_t>(b)]; });
  std::vector<std::uint8_t> near(n, 0);
  std::vector<std::uint8_t> onTree(n, 0);
  onTree[static_cast<size_t>(this->Root)] = 1;
  this->MarkNear(this->Root, 1.5 * this->Distance[static_cast<size_t>(this->Root)], near);
  for (size_t next = 0; next < order.size(); ++next)
  {
    const std::int32_t tip = order[next];
    if (near[static_cast<size_t>(tip)])
    {
      continue;
    }
    progress.Report(static_cast<double>(next) / order.size());
    // The new branch: from the tip back to the tree.
    std::vector<std::int32_t> branch;
    std::int32_t u = tip;
    while (u >= 0 && !onTree[static_cast<size_t>(u)])
    {
      branch.push_back(u);
      u = this->Parent[static_cast<size_t>(u)];
    }
    const std::int32_t junction = u >= 0 ? u : this->Root;
    const double added =
      this->Length[static_cast<size_t>(tip)] - this->Length[static_cast<size_t>(junction)];
    const bool keep =
      added > 2.0 * this->Distance[static_cast<size_t>(junction)] + 2.0 * this->Spacing;
    std::vector<double> radii;
    for (size_t m = 0; m < branch.size(); ++m)
    {
      const std::int32_t b = branch[m];
      if (m % 32 == 0)
      {
        progress.Report(static_cast<double>(next) / order.size());
      }
      this->MarkNear(b, 1.5 * this->Distance[static_cast<size_t>(b)] + this->Spacing, near);
      if (keep)
      {
        onTree[static_cast<size_t>(b)] = 1;
        if (this->Length[static_cast<size_t>(tip)] - this->Length[static_cast<size_t>(b)] <= 20.0)
        {
          radii.push_back(this->Distance[static_cast<size_t>(b)]);
        }
      }
    }
    if (keep && !radii.empty())
    {
      std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
      BranchTip t;
      t.Voxel = tip;
      t.Point = this->VoxelCenter(tip);
      t.RouteLength = this->Length[static_cast<size_t>(tip)];
      t.Radius = radii[radii.size() / 2];
      this->Tips.push_back(t);
    }
  }
  progress.Report(1.0);
}

void LumenRouteGraph::SetRoot(const Eigen::Vector3d& root, const Progress& progress)
{
  this->Root = this->NearestVoxel(root);
  this->Route(progress.Sub(0.0, 0.7));
  this->FindTips(progress.Sub(0.7, 1.0));
}

Eigen::Vector3d LumenRouteGraph::SetRootAtWidestTip(const Progress& progress)
{
  // The voxel farthest from the deepest one is an end of the lumen (as in a double sweep);
  // routed from there, every other end is a tip.
  const auto deepest = std::max_element(this->Distance.begin(), this->Distance.end());
  this->Root = static_cast<int>(deepest - this->Distance.begin());
  this->Route(progress.Sub(0.0, 0.3));
  int farthest = this->Root;
  for (size_t id = 0; id < this->Length.size(); ++id)
  {
    if (this->Length[id]<Infinity&& this->Length[id]> this->Length[static_cast<size_t>(farthest)])
    {
      farthest = static_cast<int>(id);
    }
  }
  const Eigen::Vector3d end = this->VoxelCenter(farthest);
  this->SetRoot(end, progress.Sub(0.3, 0.6));
  if (this->Tips.empty())
  {
    return end;
  }
  // That end's own radius: the median over the first 20 mm of the route to the farthest tip.
  std::vector<double> radii;
  for (std::int32_t u = this->Tips.front().Voxel; u >= 0; u = this->Parent[static_cast<size_t>(u)])
  {
    if (this->Length[static_cast<size_t>(u)] <= 20.0)
    {
      radii.push_back(this->Distance[static_cast<size_t>(u)]);
    }
  }
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const auto widest = std::max_element(this->Tips.begin(), this->Tips.end(),
    [](const BranchTip& a, const BranchTip& b) { return a.Radius < b.Radius; });
  if (widest->Radius <= radii[radii.size() / 2])
  {
    return end;
  }
  const Eigen::Vector3d at = widest->Point;
  this->SetRoot(at, progress.Sub(0.6, 1.0));
  return at;
}

Eigen::Vector3d LumenRouteGraph::SetRootAtEndNearest(
  const Eigen::Vector3d& point, const Progress& progress)
{
  std::vector<Eigen::Vector3d> ends{ this->VoxelCenter(this->Root) };
  for (const BranchTip& tip : this->Tips)
  {
    ends.push_back(tip.Point);
  }
  // Routed from the point, the end with the shortest route is the nearest along the lumen (a
  // straight-line distance would pick a tip of a neighbouring branch across the wall).
  this->Root = this->NearestVoxel(point);
  this->Route(progress.Sub(0.0, 0.4));
  Eigen::Vector3d nearest = ends.front();
  float shortest = Infinity;
  for (const Eigen::Vector3d& end : ends)
  {
    const int voxel = this->NearestVoxel(end);
    if (voxel >= 0 && this->Length[static_cast<size_t>(voxel)] < shortest)
    {
      shortest = this->Length[static_cast<size_t>(voxel)];
      nearest = end;
    }
  }
  this->SetRoot(nearest, progress.Sub(0.4, 1.0));
  return nearest;
}

std::vector<Eigen::Vector3d> LumenRouteGraph::RouteToVoxel(int voxel, bool trimStart) const
{
  std::vector<std::int32_t> chain;
  for (std::int32_t u = voxel; u >= 0; u = this->Parent[static_cast<size_t>(u)])
  {
    chain.push_back(u);
  }
  std::reverse(chain.begin(), chain.end());
  // A tip's last voxels lie in the cap at the branch's end, closer to the wall than the grid
  // resolves: the route ends where the branch still has 0.6 of its radius (its median over the
  // last 20 mm), and so starts, when the start is a tip.
  const auto trim = [this](std::vector<std::int32_t>& ids)
  {
    std::vector<double> radii;
    const double last = this->Length[static_cast<size_t>(ids.back())];
    for (auto it = ids.rbegin(); it != ids.rend(); ++it)
    {
      if (std::abs(last - this->Length[static_cast<size_t>(*it)]) > 20.0)
      {
        break;
      }
      radii.push_back(this->Distance[static_cast<size_t>(*it)]);
    }
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    const double keep = 0.6 * radii[radii.size() / 2];
    while (ids.size() > 4 && this->Distance[static_cast<size_t>(ids.back())] < keep)
    {
      ids.pop_back();
    }
  };
  trim(chain);
  if (trimStart)
  {
    std::reverse(chain.begin(), chain.end());
    trim(chain);
    std::reverse(chain.begin(), chain.end());
  }
  std::vector<Eigen::Vector3d> route;
  for (const std::int32_t u : chain)
  {
    route.push_back(this->VoxelCenter(u));
  }
  // Three passes of a five-voxel moving average take out the grid's staircase; the ends stay.
  for (int pass = 0; pass < 3 && route.size() > 4; ++pass)
  {
    std::vector<Eigen::Vector3d> smooth = route;
    for (size_t i = 2; i + 2 < route.size(); ++i)
    {
      smooth[i] = (route[i - 2] + route[i - 1] + route[i] + route[i + 1] + route[i + 2]) / 5.0;
    }
    route.swap(smooth);
  }
  return route;
}

std::vector<Eigen::Vector3d> LumenRouteGraph::RouteTo(
  const Eigen::Vector3d& to, bool trimStart) const
{
  const int voxel = this->NearestVoxel(to);
  if (voxel < 0 || this->Length[static_cast<size_t>(voxel)] >= Infinity)
  {
    throw lumen::Error("route: no route from the start reaches (" + std::to_string(to.x()) + ", " +
      std::to_string(to.y()) + ", " + std::to_string(to.z()) + ")");
  }
  return this->RouteToVoxel(voxel, trimStart);
}

int LumenRouteGraph::VoxelFacing(const Eigen::Vector3d& target, double& wallDistance) const
{
  // Each inside voxel's ball reaches the wall; the nearest ball's wall is (to a voxel) the wall
  // nearest the target. Among the balls as near, the widest is the branch's middle there.
  const auto reach = [&](size_t id)
  { return (this->VoxelCenter(static_cast<int>(id)) - target).norm() - this->Distance[id]; };
  wallDistance = std::numeric_limits<double>::max();
  for (size_t id = 0; id < this->Voxels.size(); ++id)
  {
    if (this->Length[id] < Infinity)
    {
      wallDistance = std::min(wallDistance, reach(id));
    }
  }
  int best = -1;
  double bestRadius = -1.0;
  for (size_t id = 0; id < this->Voxels.size(); ++id)
  {
    if (this->Length[id] < Infinity && reach(id) <= wallDistance + this->Spacing &&
      this->Distance[id] > bestRadius)
    {
      best = static_cast<int>(id);
      bestRadius = this->Distance[id];
    }
  }
  return best;
}

} // namespace path
} // namespace lumen
