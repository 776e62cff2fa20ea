#include "lumenLappedTexture.h"

#include "lumenError.h"
#include "lumenLappedTextureGrowth.h"
#include "lumenLappedTextureStatistics.h"
#include "lumenLappedTextureStretch.h"
#include "lumenTwoHalves.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

namespace lumen
{
namespace texture
{

using mesh::DualGraph;
using mesh::MaxDualGraphIndex;
using mesh::TriangleMesh;
using mesh::detail::TwoHalves;

using mesh::detail::HalvesProgress;
using mesh::detail::ResizeInSteps;

using detail::GrowSide;
using detail::GrowthPart;
using detail::GrowthSetup;
using detail::KeyBuckets;
using detail::MapperWorkspace;
using detail::MeanP95;
using detail::MeanP95FromHistogram;
using detail::MeanP95OfFinite;
using detail::MinimumTrianglesToSplit;
using detail::SplitBins;
using detail::Summarise;
using detail::TwoHalvesMinimum;
using detail::Vec2;
using detail::Vec3;

Eigen::Matrix3d RotationAboutAxis(const Eigen::Vector3d& axis, double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d r;
  r << c + x * x * t, x * y * t - z * s, x * z * t + y * s, //
    y * x * t + z * s, c + y * y * t, y * z * t - x * s,    //
    z * x * t - y * s, z * y * t + x * s, c + z * z * t;
  return r;
}

Eigen::Vector3d UnfoldAcrossEdge(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, const Eigen::Vector3d& f)
{
  const Eigen::Vector3d edge = b - a;
  const double length = edge.norm();
  if (length == 0.0)
  {
    return f;
  }
  const Eigen::Vector3d u = edge / length;
  // The parts of c and f away from the edge line; f must end up opposite c.
  const Eigen::Vector3d wc = (c - a) - u * u.dot(c - a);
  const Eigen::Vector3d wf = (f - a) - u * u.dot(f - a);
  if (wc.squaredNorm() == 0.0 || wf.squaredNorm() == 0.0)
  {
    return f; // f (or c) on the edge line: every rotation about the edge leaves it there
  }
  // The angle between the two triangles' normals, signed about the edge direction.
  const Eigen::Vector3d target = -wc;
  const double angle = std::atan2(u.dot(wf.cross(target)), wf.dot(target));
  return a + RotationAboutAxis(u, angle) * (f - a);
}

bool TriangleStretch(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2, const Eigen::Vector2d& u0, const Eigen::Vector2d& u1,
  const Eigen::Vector2d& u2, double& s1, double& s2, double& det)
{
  double twiceArea;
  return detail::Stretch(p0, p1, p2, u0, u1, u2, s1, s2, det, twiceArea);
}

namespace
{
void CheckRange(double value, double low, double high, const char* name, const char* unit)
{
  if (!(value >= low && value <= high))
  {
    std::ostringstream reason;
    reason << value << unit << " is outside [" << low << ", " << high << "]";
    throw lumen::ParameterError(name, reason.str());
  }
}
} // namespace

void LappedTextureParameters::Validate() const
{
  CheckRange(this->PatchSize, MinimumPatchSize, MaximumPatchSize, "patch_size", " mm");
  CheckRange(this->TexelsPerMm, MinimumTexelsPerMm, MaximumTexelsPerMm, "texels_per_mm", "");
  CheckRange(this->TextureWidth, MinimumTextureSize, MaximumTextureSize, "texture_width", "");
  CheckRange(this->TextureHeight, MinimumTextureSize, MaximumTextureSize, "texture_height", "");
  CheckRange(this->MaxStretch, MinimumMaxStretch, MaximumMaxStretch, "max_stretch", "");
}

double LappedTextureResult::Coverage() const
{
  const size_t n = this->PatchOfTriangle.size();
  return n == 0 ? 1.0 : static_cast<double>(this->CoveredTriangles) / static_cast<double>(n);
}

struct LappedTextureMapper::Workspace : detail::MapperWorkspace
{
};

LappedTextureMapper::LappedTextureMapper()
  : Work(new Workspace)
{
}

LappedTextureMapper::~LappedTextureMapper() = default;

namespace
{
template <class T>
size_t Bytes(const std::vector<T>& v)
{
  return v.capacity() * sizeof(T);
}
} // namespace

size_t LappedTextureMapper::GetMemorySize() const
{
  const LappedTextureResult& r = this->Result;
  const Workspace& w = *this->Work;
  size_t n = Bytes(r.PatchOfTriangle) + Bytes(r.CornerPoint) + Bytes(r.PointSource) +
    Bytes(r.PointTCoords) + Bytes(r.PointPlane) + Bytes(r.AreaDistortion) +
    Bytes(r.AngleDistortion) + Bytes(r.Patches);
  n += Bytes(w.Orientation) + Bytes(w.Grower) + Bytes(w.Covered) + Bytes(w.Order) +
    Bytes(w.PatchStart) + Bytes(w.PatchPoints) + Bytes(w.AllArea) + Bytes(w.AllAngle) +
    w.Parts[0].GetMemorySize() + w.Parts[1].GetMemorySize();
  for (int half = 0; half < 2; ++half)
  {
    n += Bytes(w.PatchArea[half]) + Bytes(w.PatchAngle[half]) + Bytes(w.Histogram[half]) +
      Bytes(w.Bucket[half]);
  }
  return n;
}

namespace
{

// Sizes the result for nt triangles and np points and empties what the mapping appends to. Every
// triangle gets a patch and its corner points (the grown ones as they are accepted, the
// degenerate ones a patch each), so only PatchOfTriangle needs its -1, set by
// ClassifyTriangles. Buffers are kept: no allocation when this mesh is no larger than the last.
void ResetResult(LappedTextureResult& result, vtkIdType nt, vtkIdType np, const Progress& progress)
{
  ResizeInSteps(result.PatchOfTriangle, nt, progress, 0.0);
  ResizeInSteps(result.CornerPoint, 3 * nt, progress, 0.0);
  ResizeInSteps(result.AreaDistortion, nt, progress, 0.0);
  ResizeInSteps(result.AngleDistortion, nt, progress, 0.0);
  result.PointSource.clear();
  result.PointTCoords.clear();
  result.PointPlane.clear();
  result.Patches.clear();
  // Patch borders duplicate vertices: about 1.3 np output points on tubes with 16 mm patches.
  // 1.5 np leaves room for more without the doubling a vector does when it outgrows its
  // reserve.
  result.PointSource.reserve(np + np / 2);
  result.PointTCoords.reserve(np + np / 2);
  result.PointPlane.reserve(np + np / 2);
  result.CoveredTriangles = 0;
  result.FlippedTriangles = 0;
  result.DegenerateTriangles = 0;
  result.Distortion = DistortionStats();
}

// Where a split mesh is cut in two: side 1 grows every triangle whose centroid's bin along Axis
// is above Bin. Not binned: one side grows everything.
struct SplitPlane
{
  bool Binned = false;
  int Axis = 0;
  double Origin = 0.0;
  double BinScale = 0.0; // bins per mm
  int Bin = std::numeric_limits<std::uint16_t>::max();
};

// The split axis is the longest of the finite points' box (every centroid lies in it), the
// split the median of the points along it, to a 1/SplitBins of the box (the same for the same
// mesh, whatever the threads do; about the triangles' median, two to a vertex).
SplitPlane FindSplit(
  const double* points, vtkIdType np, MapperWorkspace& w, const Progress& progress)
{
  HalvesProgress boxSteps(progress, np, 0.0, 0.5);
  const double inf = std::numeric_limits<double>::infinity();
  double boxLo[2][3] = { { inf, inf, inf }, { inf, inf, inf } };
  double boxHi[2][3] = { { -inf, -inf, -inf }, { -inf, -inf, -inf } };
  TwoHalves(np, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      // Bounds in locals, stored once: the two halves' slots share a cache line.
      double lo[3] = { inf, inf, inf };
      double hi[3] = { -inf, -inf, -inf };
      for (vtkIdType v = begin; v < end && boxSteps.Step(v); ++v)
      {
        for (int d = 0; d < 3; ++d)
        {
          const double x = points[3 * v + d];
          if (std::isfinite(x))
          {
            lo[d] = std::min(lo[d], x);
            hi[d] = std::max(hi[d], x);
          }
        }
      }
      for (int d = 0; d < 3; ++d)
      {
        boxLo[half][d] = lo[d];
        boxHi[half][d] = hi[d];
      }
    });
  boxSteps.CheckCancelled();
  SplitPlane plane;
  double lo[3], extent[3];
  for (int d = 0; d < 3; ++d)
  {
    lo[d] = std::min(boxLo[0][d], boxLo[1][d]);
    extent[d] = std::max(boxHi[0][d], boxHi[1][d]) - lo[d];
    plane.Axis = extent[d] > extent[plane.Axis] ? d : plane.Axis;
  }
  const int axis = plane.Axis;
  plane.Origin = lo[axis];
  plane.Binned = std::isfinite(extent[axis]) && extent[axis] > 0.0;
  if (!plane.Binned)
  {
    return plane;
  }
  plane.BinScale = SplitBins / extent[axis];
  const double origin = plane.Origin, binScale = plane.BinScale;
  HalvesProgress binSteps(progress, np, 0.5, 1.0);
  TwoHalves(np, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      std::vector<std::uint32_t>& histogram = w.Histogram[half];
      histogram.assign(SplitBins, 0);
      for (vtkIdType v = begin; v < end && binSteps.Step(v); ++v)
      {
        const double b = (points[3 * v + axis] - origin) * binScale;
        if (std::isfinite(b))
        {
          ++histogram[std::clamp(static_cast<int>(b), 0, SplitBins - 1)];
        }
      }
    });
  binSteps.CheckCancelled();
  vtkIdType total = 0;
  for (int b = 0; b < SplitBins; ++b)
  {
    total += w.Histogram[0][b] + w.Histogram[1][b];
  }
  vtkIdType below = 0;
  int splitBin = 0;
  while (splitBin < SplitBins - 1 &&
    2 * (below + w.Histogram[0][splitBin] + w.Histogram[1][splitBin]) < total)
  {
    below += w.Histogram[0][splitBin] + w.Histogram[1][splitBin];
    ++splitBin;
  }
  plane.Bin = splitBin;
  return plane;
}

// In one pass over the triangles: the degenerate ones, the side that grows each one (0 when
// the mesh is not split), -1 for a degenerate one (one load says whether a side may take a
// triangle), and every triangle's patch set to none. Returns the mean edge length, from every
// 16th triangle's longest edge.
double ClassifyTriangles(const double* points, const TriangleMesh& mesh, const SplitPlane& plane,
  MapperWorkspace& w, LappedTextureResult& result, const Progress& progress)
{
  HalvesProgress steps(progress, mesh.NumberOfTriangles);
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType* conn = mesh.Connectivity;
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };
  w.Grower.resize(nt);
  double edgeSum[2] = { 0.0, 0.0 };
  vtkIdType edgeCount[2] = { 0, 0 };
  const bool binned = plane.Binned;
  const int axis = plane.Axis;
  const double origin = plane.Origin, binScale = plane.BinScale;
  const int splitBin = plane.Bin;
  TwoHalves(nt, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      // Sums in locals, stored once: the two halves' slots share a cache line.
      double sum = 0.0;
      vtkIdType count = 0;
      signed char* const grower = w.Grower.data();
      std::int32_t* const patchOf = result.PatchOfTriangle.data();
      for (vtkIdType t = begin; t < end && steps.Step(t); ++t)
      {
        const vtkIdType* c = conn + 3 * t;
        const Vec3 p0 = P(c[0]), p1 = P(c[1]), p2 = P(c[2]);
        const double longest =
          std::max({ (p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm() });
        // Twice the area over 1e-12 times the longest edge squared, compared squared.
        const double twiceArea2 = (p1 - p0).cross(p2 - p0).squaredNorm();
        const bool isDegenerate = (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] ||
          !(twiceArea2 > 1e-24 * longest * longest));
        patchOf[t] = -1;
        if (t % 16 == 0)
        {
          sum += std::sqrt(longest);
          ++count;
        }
        signed char side = 0;
        if (binned)
        {
          // The centroid's bin, the division by 3 folded into the scale (no division here).
          const double b = (p0[axis] + p1[axis] + p2[axis] - 3.0 * origin) * (binScale / 3.0);
          const int where =
            std::isfinite(b) ? std::clamp(static_cast<int>(b), 0, SplitBins - 1) : 0;
          side = where > splitBin ? 1 : 0;
        }
        grower[t] = isDegenerate ? -1 : side;
      }
      edgeSum[half] = sum;
      edgeCount[half] = count;
    });
  steps.CheckCancelled();
  return (edgeSum[0] + edgeSum[1]) / std::max<vtkIdType>(1, edgeCount[0] + edgeCount[1]);
}

// Side 1's patches and points after side 0's (their ids moved on by side 0's counts), and the
// totals of both sides.
void MergeSides(MapperWorkspace& w, LappedTextureResult& result, vtkIdType nt, bool split,
  const Progress& progress)
{
  GrowthPart& s0 = w.Parts[0];
  const std::int32_t patchOffset = static_cast<std::int32_t>(result.Patches.size());
  const std::int32_t pointOffset = static_cast<std::int32_t>(result.PointSource.size());
  vtkIdType grown = s0.Grown;
  vtkIdType flippedCount = s0.Flipped;
  if (split)
  {
    GrowthPart& s1 = w.Parts[1];
    // The point arrays copied at once, one by each thread, in pieces between progress steps.
    HalvesProgress copySteps(progress, 3 * static_cast<vtkIdType>(s1.PointSource.size()), 0.0, 0.5);
    auto append = [&copySteps](auto& to, const auto& from)
    {
      constexpr size_t Piece = HalvesProgress::Interval;
      for (size_t i = 0; i < from.size(); i += Piece)
      {
        to.insert(to.end(), from.begin() + i, from.begin() + std::min(from.size(), i + Piece));
        if (!copySteps.Step(HalvesProgress::Interval))
        {
          return;
        }
      }
    };
    TwoHalves(2, 0,
      [&](vtkIdType, vtkIdType, int half)
      {
        if (half == 0)
        {
          result.Patches.insert(result.Patches.end(), s1.Patches.begin(), s1.Patches.end());
          append(result.PointSource, s1.PointSource);
          append(result.PointTCoords, s1.PointTCoords);
        }
        else
        {
          append(result.PointPlane, s1.PointPlane);
        }
      });
    copySteps.CheckCancelled();
    grown += s1.Grown;
    flippedCount += s1.Flipped;
    progress.Report(0.5);
    HalvesProgress steps(progress, nt, 0.5, 1.0);
    TwoHalves(nt, TwoHalvesMinimum,
      [&](vtkIdType begin, vtkIdType end, int)
      {
        for (vtkIdType t = begin; t < end && steps.Step(t); ++t)
        {
          if (w.Grower[t] == 1) // side 1's (degenerate triangles are not grown)
          {
            result.PatchOfTriangle[t] += patchOffset;
            for (int k = 0; k < 3; ++k)
            {
              result.CornerPoint[3 * t + k] += pointOffset;
            }
          }
        }
      });
    steps.CheckCancelled();
  }
  w.AllFinite = w.Parts[0].Finite && (!split || w.Parts[1].Finite);
  w.Grown = grown;
  w.Flipped = flippedCount;
}

// Degenerate triangles (grown by no side): a patch each, laid along their longest edge (zero
// area in the plane).
void PlaceDegenerateTriangles(const double* points, const TriangleMesh& mesh, double texScaleU,
  MapperWorkspace& w, LappedTextureResult& result, const Progress& progress)
{
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType* conn = mesh.Connectivity;
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };
  GrowthPart& s0 = w.Parts[0];
  auto place = [&](vtkIdType v, vtkIdType patch, const Vec2& uv)
  {
    s0.Placed[v][0] = s0.Stamp + static_cast<std::int32_t>(patch);
    s0.Placed[v][1] = static_cast<std::int32_t>(result.PointSource.size());
    result.PointSource.push_back(static_cast<std::int32_t>(v));
    result.PointTCoords.push_back({ 0.0f, 0.0f });
    result.PointPlane.push_back({ uv.x(), uv.y() });
    w.PatchPoints.push_back(s0.Placed[v][1]);
  };
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (t % HalvesProgress::Interval == 0)
    {
      progress.Report(static_cast<double>(t) / static_cast<double>(nt));
    }
    if (w.Grower[t] >= 0)
    {
      continue;
    }
    const vtkIdType patch = static_cast<vtkIdType>(result.Patches.size());
    const vtkIdType* c = conn + 3 * t;
    Vec3 direction = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 d = P(c[(k + 1) % 3]) - P(c[k]);
      if (d.squaredNorm() > direction.squaredNorm())
      {
        direction = d;
      }
    }
    if (direction.squaredNorm() > 0.0)
    {
      direction.normalize();
    }
    w.PatchPoints.clear();
    const Vec3 origin = P(c[0]);
    for (int k = 0; k < 3; ++k)
    {
      if (s0.Placed[c[k]][0] != s0.Stamp + patch)
      {
        place(c[k], patch, Vec2(direction.dot(P(c[k]) - origin), 0.0));
      }
      result.CornerPoint[3 * t + k] = s0.Placed[c[k]][1];
    }
    for (vtkIdType point : w.PatchPoints)
    {
      result.PointTCoords[point] = {
        static_cast<float>(0.5 + texScaleU * result.PointPlane[point][0]), 0.5f
      };
    }
    result.PatchOfTriangle[t] = static_cast<std::int32_t>(patch);
    result.AreaDistortion[t] = result.AngleDistortion[t] = std::numeric_limits<float>::quiet_NaN();
    PatchInfo info;
    info.Seed = t;
    info.NumberOfTriangles = 1;
    bool finite = true;
    for (int k = 0; k < 3; ++k)
    {
      const auto& tcoords = result.PointTCoords[result.CornerPoint[3 * t + k]];
      finite = finite && std::isfinite(tcoords[0]) && std::isfinite(tcoords[1]);
    }
    if (finite)
    {
      ++w.DegenerateCovered;
      info.Area = 0.5 * (P(c[1]) - P(c[0])).cross(P(c[2]) - P(c[0])).norm();
    }
    result.Patches.push_back(info);
    ++result.DegenerateTriangles;
  }
}

// The metrics of a result whose texture coordinates are all finite: every grown triangle was
// measured as it was accepted, every patch as it closed, so only the mesh's percentiles are
// left (from the sides' histograms when the mesh was split).
void SummariseMetrics(MapperWorkspace& w, LappedTextureResult& result, vtkIdType nt, bool split)
{
  result.CoveredTriangles = w.Grown + w.DegenerateCovered;
  result.FlippedTriangles = w.Flipped;
  DistortionStats& s = result.Distortion;
  if (w.Grown == 0)
  {
    return;
  }
  TwoHalves(nt, TwoHalvesMinimum,
    [&](vtkIdType, vtkIdType, int half)
    {
      const std::vector<float>& values = half == 0 ? result.AreaDistortion : result.AngleDistortion;
      double& mean = half == 0 ? s.AreaMean : s.AngleMean;
      double& p95 = half == 0 ? s.AreaP95 : s.AngleP95;
      if (!split)
      {
        MeanP95OfFinite(values, mean, p95, w.Histogram[half], w.Bucket[half]);
        return;
      }
      const GrowthPart& s0 = w.Parts[0];
      const GrowthPart& s1 = w.Parts[1];
      std::vector<std::uint32_t>& histogram = w.Histogram[half];
      histogram.resize(KeyBuckets);
      for (size_t b = 0; b < KeyBuckets; ++b)
      {
        histogram[b] = s0.KeyHistogram[half][b] + s1.KeyHistogram[half][b];
      }
      MeanP95FromHistogram(values, histogram, s0.KeyCount[half] + s1.KeyCount[half],
        s0.KeySum[half] + s1.KeySum[half], mean, p95, w.Bucket[half]);
    });
}

// The triangles patch by patch (a counting sort) into w.PatchStart and w.Order.
void SortTrianglesByPatch(MapperWorkspace& w, const LappedTextureResult& result, vtkIdType nt)
{
  const vtkIdType nPatches = static_cast<vtkIdType>(result.Patches.size());
  w.PatchStart.assign(nPatches + 1, 0);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (result.PatchOfTriangle[t] >= 0)
    {
      ++w.PatchStart[result.PatchOfTriangle[t] + 1];
    }
  }
  for (vtkIdType patch = 0; patch < nPatches; ++patch)
  {
    w.PatchStart[patch + 1] += w.PatchStart[patch];
  }
  w.Order.resize(w.PatchStart[nPatches]);
  std::vector<vtkIdType> next(w.PatchStart.begin(), w.PatchStart.end() - 1);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (result.PatchOfTriangle[t] >= 0)
    {
      w.Order[next[result.PatchOfTriangle[t]]++] = t;
    }
  }
}

} // namespace

const LappedTextureResult& LappedTextureMapper::Map(const double* points, const TriangleMesh& mesh,
  const DualGraph& graph, const LappedTextureParameters& parameters, const Progress& progress)
{
  parameters.Validate();
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType np = mesh.NumberOfPoints;
  if (static_cast<vtkIdType>(graph.EdgeNeighbor.size()) != 3 * nt)
  {
    throw lumen::Error("lapped texture: the dual graph does not belong to this mesh");
  }
  // 32-bit ids: every output point belongs to a triangle corner, so 3 * nt bounds them all.
  if (3 * nt > MaxDualGraphIndex || np > MaxDualGraphIndex)
  {
    throw lumen::Error("lapped texture: " + std::to_string(nt) + " triangles and " +
      std::to_string(np) + " points; at most " + std::to_string(MaxDualGraphIndex / 3) +
      " triangles and " + std::to_string(MaxDualGraphIndex) + " points are supported");
  }
  Workspace& w = *this->Work;
  LappedTextureResult& result = this->Result;
  ResetResult(result, nt, np, progress);
  if (nt == 0)
  {
    return result;
  }
  w.Orientation.resize(nt);
  w.DegenerateCovered = 0;
  w.AllFinite = true;
  // Large meshes are split into two spatial halves grown at once.
  const bool split = nt >= MinimumTrianglesToSplit;
  // Progress: the passes over the mesh, then the growth (most of the time), then the merge.
  const SplitPlane plane = split ? FindSplit(points, np, w, progress.Sub(0.0, 0.02)) : SplitPlane();
  const double meanEdge =
    ClassifyTriangles(points, mesh, plane, w, result, progress.Sub(0.02, 0.05));

  GrowthSetup setup;
  setup.Points = points;
  setup.Connectivity = mesh.Connectivity;
  setup.NumberOfTriangles = nt;
  setup.NumberOfPoints = np;
  setup.EdgeNeighbor = graph.EdgeNeighbor.data();
  setup.Parameters = &parameters;
  setup.Reporter = &progress;
  setup.Split = split;
  setup.Radius = 0.5 * parameters.PatchSize;
  // Cells about an edge wide: a query meets a few cells of a few boundary edges each.
  setup.CellSize = std::max(meanEdge, 2.0 * setup.Radius / 256.0);
  setup.Tolerance = 1e-9 * std::max(setup.Radius, meanEdge);
  setup.TexScaleU = parameters.TexelsPerMm / parameters.TextureWidth;
  setup.TexScaleV = parameters.TexelsPerMm / parameters.TextureHeight;
  setup.ReportingThread = std::this_thread::get_id();
  setup.ProgressBegin = 0.05;
  setup.ProgressEnd = 0.9;
  w.Finished.store(0);
  detail::PreparePlacements(setup, w, split ? 2 : 1);
  if (split)
  {
    detail::GrowBothSides(setup, w, result);
  }
  else
  {
    GrowSide(setup, w, result, 0);
  }
  progress.Report(0.9);

  MergeSides(w, result, nt, split, progress.Sub(0.9, 0.93));
  PlaceDegenerateTriangles(points, mesh, setup.TexScaleU, w, result, progress.Sub(0.93, 0.96));
  if (w.AllFinite)
  {
    SummariseMetrics(w, result, nt, split);
  }
  else
  {
    this->MeasureAgain(points, mesh);
  }
  progress.Report(1.0);
  return result;
}

// The slow path, for a result with non-finite texture coordinates (only from non-finite input
// points): measures every triangle again from the output, leaving the uncovered ones out.
void LappedTextureMapper::MeasureAgain(const double* points, const TriangleMesh& mesh)
{
  Workspace& w = *this->Work;
  LappedTextureResult& result = this->Result;
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType* conn = mesh.Connectivity;
  // A degenerate triangle is grown by no side.
  const auto degenerate = [&w](vtkIdType t) { return w.Grower[t] < 0; };
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };
  SortTrianglesByPatch(w, result, nt);
  w.Covered.resize(nt);
  // Metrics, measured on the output coordinates (in mm of the patch plane), two halves at once.
  vtkIdType covered[2] = { 0, 0 }, flipped[2] = { 0, 0 };
  TwoHalves(nt, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      // Counted in locals, stored once: the halves' counters share a cache line.
      vtkIdType coveredHere = 0, flippedHere = 0;
      for (vtkIdType t = begin; t < end; ++t)
      {
        result.AreaDistortion[t] = result.AngleDistortion[t] = nan;
        w.Covered[t] = 0;
        if (result.PatchOfTriangle[t] < 0)
        {
          continue;
        }
        bool finite = true;
        Vec2 uv[3];
        for (int k = 0; k < 3; ++k)
        {
          const vtkIdType point = result.CornerPoint[3 * t + k];
          finite = finite && point >= 0 && std::isfinite(result.PointTCoords[point][0]) &&
            std::isfinite(result.PointTCoords[point][1]);
          if (point >= 0)
          {
            uv[k] = Vec2(result.PointPlane[point][0], result.PointPlane[point][1]);
          }
        }
        if (!finite)
        {
          continue;
        }
        w.Covered[t] = 1;
        ++coveredHere;
        if (degenerate(t))
        {
          continue;
        }
        const vtkIdType* c = conn + 3 * t;
        double s1, s2, det;
        TriangleStretch(P(c[0]), P(c[1]), P(c[2]), uv[0], uv[1], uv[2], s1, s2, det);
        flippedHere += det * w.Orientation[t] <= 0.0 ? 1 : 0;
        result.AreaDistortion[t] = static_cast<float>(std::abs(s1 * s2 - 1.0));
        result.AngleDistortion[t] = static_cast<float>(s2 > 0.0 ? s1 / s2 - 1.0 : HUGE_VAL);
      }
      covered[half] = coveredHere;
      flipped[half] = flippedHere;
    });
  result.CoveredTriangles = covered[0] + covered[1];
  result.FlippedTriangles = flipped[0] + flipped[1];

  // Per patch: surface area and distortion over its covered triangles; overall: over all
  // covered non-degenerate triangles.
  const vtkIdType patches = static_cast<vtkIdType>(result.Patches.size());
  TwoHalves(patches, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      std::vector<float>& area = w.PatchArea[half];
      std::vector<float>& angle = w.PatchAngle[half];
      for (vtkIdType patch = begin; patch < end; ++patch)
      {
        area.clear();
        angle.clear();
        double surface = 0.0;
        for (vtkIdType i = w.PatchStart[patch]; i < w.PatchStart[patch + 1]; ++i)
        {
          const vtkIdType t = w.Order[i];
          if (!w.Covered[t])
          {
            continue;
          }
          const vtkIdType* c = conn + 3 * t;
          surface += 0.5 * (P(c[1]) - P(c[0])).cross(P(c[2]) - P(c[0])).norm();
          if (!degenerate(t))
          {
            area.push_back(result.AreaDistortion[t]);
            angle.push_back(result.AngleDistortion[t]);
          }
        }
        result.Patches[patch].Area = surface;
        result.Patches[patch].Distortion = Summarise(area, angle);
      }
    });
  w.AllArea.clear();
  w.AllAngle.clear();
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (w.Covered[t] && !degenerate(t))
    {
      w.AllArea.push_back(result.AreaDistortion[t]);
      w.AllAngle.push_back(result.AngleDistortion[t]);
    }
  }
  if (!w.AllArea.empty())
  {
    DistortionStats& s = result.Distortion;
    TwoHalves(static_cast<vtkIdType>(nt), TwoHalvesMinimum,
      [&](vtkIdType, vtkIdType, int half)
      {
        if (half == 0)
        {
          MeanP95(w.AllArea, s.AreaMean, s.AreaP95);
        }
        else
        {
          MeanP95(w.AllAngle, s.AngleMean, s.AngleP95);
        }
      });
  }
}

LappedTextureResult ComputeLappedTexture(const double* points, const TriangleMesh& mesh,
  const DualGraph& graph, const LappedTextureParameters& parameters, const Progress& progress)
{
  LappedTextureMapper mapper;
  mapper.Map(points, mesh, graph, parameters, progress);
  return mapper.TakeResult();
}

} // namespace texture
} // namespace lumen
