// The splotch layers of a lapped mapping (Praun et al.'s overlapping patches): each patch grown
// on past its own triangles up to the outer radius, with the mapping's fold, stretch and overlap
// checks.
#include "lumenError.h"
#include "lumenLappedTexture.h"
#include "lumenLappedTextureOverlap.h"
#include "lumenLappedTextureStretch.h"
#include "lumenTwoHalves.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace lumen
{
namespace texture
{

using mesh::DualGraph;
using mesh::TriangleMesh;
using mesh::detail::ResizeInSteps;

namespace
{

using detail::Cross2;
using detail::PatchGrid;
using detail::PlaneTriangle;
using detail::Vec2;
using detail::Vec3;

// The base triangles patch by patch (a counting sort), which are degenerate, and the mean edge
// length (from every 16th triangle's longest edge).
struct BasePatches
{
  std::vector<vtkIdType> Start; // per patch: its first entry in Order; one more at the end
  std::vector<vtkIdType> Order;
  std::vector<signed char> Degenerate;
  double MeanEdge = 0.0;
};

BasePatches SortByPatch(const double* points, const TriangleMesh& mesh,
  const LappedTextureResult& base, const Progress& progress)
{
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType* conn = mesh.Connectivity;
  const vtkIdType nPatches = static_cast<vtkIdType>(base.Patches.size());
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };
  BasePatches sorted;
  sorted.Start.assign(nPatches + 1, 0);
  ResizeInSteps(sorted.Order, nt, progress, 0.0);
  ResizeInSteps(sorted.Degenerate, nt, progress, 0.0);
  double edgeSum = 0.0;
  vtkIdType edgeCount = 0;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (t % 65536 == 0)
    {
      progress.Report(0.0);
    }
    const vtkIdType patch = base.PatchOfTriangle[t];
    if (patch < 0 || patch >= nPatches)
    {
      throw lumen::Error("splotch layers: triangle " + std::to_string(t) + " has no patch");
    }
    ++sorted.Start[patch + 1];
    const vtkIdType* c = conn + 3 * t;
    const Vec3 p0 = P(c[0]), p1 = P(c[1]), p2 = P(c[2]);
    const double longest =
      std::max({ (p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm() });
    sorted.Degenerate[t] = (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] ||
      !((p1 - p0).cross(p2 - p0).norm() > 1e-12 * longest));
    if (t % 16 == 0)
    {
      edgeSum += std::sqrt(longest);
      ++edgeCount;
    }
  }
  for (vtkIdType patch = 0; patch < nPatches; ++patch)
  {
    sorted.Start[patch + 1] += sorted.Start[patch];
  }
  std::vector<vtkIdType> next(sorted.Start.begin(), sorted.Start.end() - 1);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    sorted.Order[next[base.PatchOfTriangle[t]]++] = t;
  }
  sorted.MeanEdge = edgeSum / std::max<vtkIdType>(1, edgeCount);
  return sorted;
}

// Grows each base patch on over its neighbours' triangles into the layers. Per vertex and
// triangle it keeps the patch that last placed / took it (stamps, never cleared).
class SplotchGrowth
{
public:
  SplotchGrowth(const double* points, const TriangleMesh& mesh, const DualGraph& graph,
    const LappedTextureResult& base, const LappedTextureParameters& parameters, double outerRadius,
    const BasePatches& sorted, SplotchLayers& layers, const Progress& progress)
    : Points(points)
    , Conn(mesh.Connectivity)
    , Graph(graph)
    , Base(base)
    , Parameters(parameters)
    , OuterRadius(outerRadius)
    , Sorted(sorted)
    , Layers(layers)
  {
    // Per vertex and triangle the patch that last placed / took it: none yet. Grown in steps
    // with reports between them (a mesh of millions of triangles needs some 100 MB here).
    ResizeInSteps(this->VertexPatch, mesh.NumberOfPoints, progress, 0.0);
    ResizeInSteps(this->VertexPoint, mesh.NumberOfPoints, progress, 0.0);
    ResizeInSteps(this->VertexUV, mesh.NumberOfPoints, progress, 0.0);
    ResizeInSteps(this->TrianglePatch, mesh.NumberOfTriangles, progress, 0.0);
    ResizeInSteps(this->Orientation, mesh.NumberOfTriangles, progress, 0.0);
    std::fill(this->VertexPatch.begin(), this->VertexPatch.end(), -1);
    std::fill(this->VertexPoint.begin(), this->VertexPoint.end(), -1);
    std::fill(this->TrianglePatch.begin(), this->TrianglePatch.end(), -1);
    this->CellSize = std::max(1.5 * sorted.MeanEdge, 2.0 * outerRadius / 256.0);
    this->Tolerance = 1e-9 * std::max(outerRadius, sorted.MeanEdge);
  }

  /// The overlays of one patch (none for an empty or degenerate one), reporting `progress` at
  /// `fraction` now and then (a patch can take long where its overlays meet many triangles).
  void Grow(vtkIdType patch, const Progress& progress, double fraction)
  {
    const vtkIdType first = this->Sorted.Start[patch], last = this->Sorted.Start[patch + 1];
    if (last - first == 0 || this->Sorted.Degenerate[this->Sorted.Order[first]])
    {
      return;
    }
    this->Grid.Reset(Vec2::Zero(), this->OuterRadius, this->CellSize);
    this->Front.clear();
    this->TakeOwnTriangles(patch, first, last);
    const double angle = this->Base.Patches[patch].Rotation;
    const double ca = std::cos(angle), sa = std::sin(angle);
    for (size_t head = 0; head < this->Front.size(); ++head)
    {
      if (head % 4096 == 4095)
      {
        progress.Report(fraction);
      }
      const auto [t, parentEdge] = this->Front[head];
      if (this->TrianglePatch[t] != patch)
      {
        this->Step(patch, t, parentEdge, ca, sa);
      }
    }
  }

private:
  Vec3 P(vtkIdType v) const
  {
    return Vec3(this->Points[3 * v], this->Points[3 * v + 1], this->Points[3 * v + 2]);
  }

  // The neighbours of triangle t that are not the patch's and not degenerate, to the front.
  void PushNeighbours(vtkIdType patch, vtkIdType t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType n = this->Graph.EdgeNeighbor[3 * t + k];
      if (n >= 0 && this->TrianglePatch[n] != patch && !this->Sorted.Degenerate[n])
      {
        this->Front.push_back({ n, 3 * t + k });
      }
    }
  }

  // The patch's own triangles: their plane coordinates, orientation (a connected patch keeps
  // one, measured here as the sign of the map) and the grid; their neighbours start the front.
  void TakeOwnTriangles(vtkIdType patch, vtkIdType first, vtkIdType last)
  {
    for (vtkIdType i = first; i < last; ++i)
    {
      const vtkIdType t = this->Sorted.Order[i];
      const vtkIdType* c = this->Conn + 3 * t;
      Vec2 corner[3];
      for (int k = 0; k < 3; ++k)
      {
        const vtkIdType point = this->Base.CornerPoint[3 * t + k];
        corner[k] = Vec2(this->Base.PointPlane[point][0], this->Base.PointPlane[point][1]);
        this->VertexPatch[c[k]] = patch;
        this->VertexPoint[c[k]] = point;
        this->VertexUV[c[k]] = corner[k];
      }
      double s1, s2, det;
      TriangleStretch(P(c[0]), P(c[1]), P(c[2]), corner[0], corner[1], corner[2], s1, s2, det);
      this->Orientation[t] = det > 0.0 ? 1 : -1;
      this->TrianglePatch[t] = patch;
      this->Grid.Add(PlaneTriangle(corner));
    }
    for (vtkIdType i = first; i < last; ++i)
    {
      this->PushNeighbours(patch, this->Sorted.Order[i]);
    }
  }

  // Growth past the patch's own border, as in the mapping, up to the outer radius: triangle t
  // across the parent's half-edge `parentEdge`, into the layers when it passes the checks.
  void Step(vtkIdType patch, vtkIdType t, vtkIdType parentEdge, double ca, double sa)
  {
    const vtkIdType parent = parentEdge / 3;
    const detail::EdgeStep step = detail::StepAcross(this->Conn, t, parentEdge);
    const vtkIdType va = step.A, vb = step.B, vc = step.C, vf = step.F;
    const vtkIdType* tc = this->Conn + 3 * t;
    const signed char orient = static_cast<signed char>(
      step.SameWinding ? this->Orientation[parent] : -this->Orientation[parent]);
    const Vec2 ua = this->VertexUV[va], ub = this->VertexUV[vb], uc = this->VertexUV[vc];
    const bool isNew = this->VertexPatch[vf] != patch;
    Vec2 uf;
    if (isNew)
    {
      detail::ChildFrame frame;
      uf = detail::UnfoldedUV(P(va), P(vb), P(vc), P(vf), ua, ub, uc, frame);
      if (uf.squaredNorm() > this->OuterRadius * this->OuterRadius)
      {
        return;
      }
    }
    else
    {
      uf = this->VertexUV[vf];
    }
    bool ok = Cross2(ub - ua, uc - ua) * Cross2(ub - ua, uf - ua) < 0.0;
    Vec2 corner[3];
    for (int i = 0; i < 3; ++i)
    {
      corner[i] = tc[i] == vf ? uf : this->VertexUV[tc[i]];
    }
    const double maxStretch = this->Parameters.MaxStretch;
    if (ok && !isNew)
    {
      double s1, s2, det;
      TriangleStretch(P(tc[0]), P(tc[1]), P(tc[2]), corner[0], corner[1], corner[2], s1, s2, det);
      ok = det * orient > 0.0 && s1 <= maxStretch && s2 * maxStretch >= 1.0;
    }
    if (ok)
    {
      const PlaneTriangle candidate(corner);
      ok = !this->Parameters.CheckOverlap || !this->Grid.Overlaps(candidate, this->Tolerance);
      if (ok)
      {
        this->Grid.Add(candidate);
      }
    }
    if (!ok)
    {
      return;
    }
    SplotchLayers& layers = this->Layers;
    if (isNew)
    {
      const double texScaleU = this->Parameters.TexelsPerMm / this->Parameters.TextureWidth;
      const double texScaleV = this->Parameters.TexelsPerMm / this->Parameters.TextureHeight;
      this->VertexPatch[vf] = patch;
      this->VertexUV[vf] = uf;
      this->VertexPoint[vf] = static_cast<vtkIdType>(this->Base.PointSource.size()) +
        static_cast<vtkIdType>(layers.PointSource.size());
      layers.PointSource.push_back(vf);
      layers.PointTCoords.push_back(
        { static_cast<float>(0.5 + texScaleU * (ca * uf.x() - sa * uf.y())),
          static_cast<float>(0.5 + texScaleV * (sa * uf.x() + ca * uf.y())) });
    }
    this->TrianglePatch[t] = patch;
    this->Orientation[t] = orient;
    layers.Triangle.push_back(t);
    layers.Patch.push_back(patch);
    for (int i = 0; i < 3; ++i)
    {
      layers.CornerPoint.push_back(this->VertexPoint[tc[i]]);
    }
    this->PushNeighbours(patch, t);
  }

  const double* Points;
  const vtkIdType* Conn;
  const DualGraph& Graph;
  const LappedTextureResult& Base;
  const LappedTextureParameters& Parameters;
  const double OuterRadius;
  const BasePatches& Sorted;
  SplotchLayers& Layers;
  double CellSize = 0.0;
  double Tolerance = 0.0;
  std::vector<vtkIdType> VertexPatch, VertexPoint;
  std::vector<Vec2> VertexUV;
  std::vector<vtkIdType> TrianglePatch;
  std::vector<signed char> Orientation;
  std::vector<std::array<vtkIdType, 2>> Front;
  PatchGrid Grid;
};

} // namespace

SplotchLayers ComputeSplotchLayers(const double* points, const TriangleMesh& mesh,
  const DualGraph& graph, const LappedTextureResult& base,
  const LappedTextureParameters& parameters, double outerRadius, const Progress& progress)
{
  parameters.Validate();
  const vtkIdType nt = mesh.NumberOfTriangles;
  if (static_cast<vtkIdType>(graph.EdgeNeighbor.size()) != 3 * nt ||
    static_cast<vtkIdType>(base.PatchOfTriangle.size()) != nt)
  {
    throw lumen::Error(
      "splotch layers: the dual graph or the mapping does not belong to this mesh");
  }
  if (!std::isfinite(outerRadius))
  {
    throw lumen::ParameterError("splotch radius must be a finite number of mm");
  }
  SplotchLayers layers;
  if (nt == 0 || !(outerRadius > 0.5 * parameters.PatchSize))
  {
    return layers;
  }
  // Room for about as many overlay cells as the patches' outer discs hold beyond the patches
  // themselves (reserved, not touched: a vector of millions of entries that outgrew its
  // capacity would be copied whole, for seconds without a progress report).
  double surface = 0.0;
  for (const PatchInfo& info : base.Patches)
  {
    surface += info.Area;
  }
  const double discs = static_cast<double>(base.Patches.size()) * M_PI * outerRadius * outerRadius;
  const double perTriangle = surface / static_cast<double>(nt);
  const double estimate = perTriangle > 0.0 ? 1.1 * (discs - surface) / perTriangle : 0.0;
  const auto expected =
    static_cast<size_t>(std::clamp(estimate, 0.0, 16.0 * static_cast<double>(nt)));
  layers.Triangle.reserve(expected);
  layers.Patch.reserve(expected);
  layers.CornerPoint.reserve(3 * expected);
  layers.PointSource.reserve(expected / 2);
  layers.PointTCoords.reserve(expected / 2);
  const BasePatches sorted = SortByPatch(points, mesh, base, progress);
  SplotchGrowth growth(
    points, mesh, graph, base, parameters, outerRadius, sorted, layers, progress);
  const vtkIdType nPatches = static_cast<vtkIdType>(base.Patches.size());
  for (vtkIdType patch = 0; patch < nPatches; ++patch)
  {
    const double fraction = static_cast<double>(patch) / static_cast<double>(nPatches);
    growth.Grow(patch, progress, fraction);
    if (patch % 32 == 0)
    {
      progress.Report(fraction);
    }
  }
  progress.Report(1.0);
  return layers;
}

} // namespace texture
} // namespace lumen
