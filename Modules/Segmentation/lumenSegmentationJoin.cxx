// Segment(): the front's evolution (lumenSegmentation.cxx), then the joining of the pieces the
// seeds lie in. A stretch of lumen narrowed to a channel of a voxel or two (a collapsed stretch of
// colon) stops a front whose curvature term rounds it off and whose pre-smoothing blurs the
// channel into the wall: the mask then holds seeds in separate pieces, though the user put them
// all in one lumen. Each piece a seed lies in is joined, nearest first, to the first seed's:
// the two voxels of the joined part and of that piece nearest each other across the gap (a
// breadth-first search through the voxels outside the mask); when they are at most JoinGapMm
// apart, a second front runs from bubbles at both and half-way between them, in a box around
// the gap that does not grow, with no curvature term, little pre-smoothing and (threshold speed)
// the band's upper bound at -400 HU, so that the partial-volume voxels of a channel narrower
// than two voxels count as lumen. Its mask joins the result when it connects the two pieces;
// otherwise the result stays as it was and a warning says where the gap is.
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenMaskPieces.h"
#include "lumenSegmentationInternal.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkNew.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace lumen
{
namespace segmentation
{
namespace
{

/// The band's upper bound (HU) of the second front with threshold speed: a voxel with about 40 %
/// gas (-1000 HU) against soft tissue (+40 HU), so a channel narrower than two voxels still shows.
constexpr double JoinUpperHU = -400.0;
/// Joins at most this many pieces to the first seed's.
constexpr int MaximumJoins = 8;

std::string Number(double value)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << value;
  return text.str();
}

std::string Point(const Eigen::Vector3d& p)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << '(' << p.x() << ", " << p.y() << ", " << p.z()
       << ") mm";
  return text.str();
}

/// The box (volume indices, inclusive) around two points with `margin` mm on every side.
std::array<int, 6> BoxAround(
  const ImageGeometry& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin)
{
  std::array<int, 6> box{ g.Size[0], g.Size[1], g.Size[2], -1, -1, -1 };
  for (int corner = 0; corner < 64; ++corner)
  {
    // The corners of both points' cubes of side 2 x margin.
    const Eigen::Vector3d& centre = corner < 32 ? a : b;
    const Eigen::Vector3d offset((corner & 1) ? margin : -margin, (corner & 2) ? margin : -margin,
      (corner & 4) ? margin : -margin);
    const Eigen::Vector3d x = g.PhysicalToIndex(centre + offset);
    for (int d = 0; d < 3; ++d)
    {
      box[d] = std::min(box[d], static_cast<int>(std::floor(x[d])));
      box[d + 3] = std::max(box[d + 3], static_cast<int>(std::ceil(x[d])));
    }
  }
  for (int d = 0; d < 3; ++d)
  {
    box[d] = std::clamp(box[d], 0, g.Size[d] - 1);
    box[d + 3] = std::clamp(box[d + 3], 0, g.Size[d] - 1);
  }
  return box;
}

/// The voxel outside the mask with the lowest intensity within `radius` mm of `centre` (the
/// gas of a narrow channel in the gap), or -1.
std::int64_t DarkestNear(
  vtkImageData* volume, const MaskPieces& pieces, const Eigen::Vector3d& centre, double radius)
{
  const ImageGeometry& g = pieces.Geometry;
  const Eigen::Vector3d x = g.PhysicalToIndex(centre);
  const int reach[3] = { static_cast<int>(std::ceil(radius / g.Spacing[0])),
    static_cast<int>(std::ceil(radius / g.Spacing[1])),
    static_cast<int>(std::ceil(radius / g.Spacing[2])) };
  std::int64_t best = -1;
  double darkest = 1e300;
  for (int c = -reach[2]; c <= reach[2]; ++c)
    for (int b = -reach[1]; b <= reach[1]; ++b)
      for (int a = -reach[0]; a <= reach[0]; ++a)
      {
        const std::int64_t i = std::lround(x.x()) + a, j = std::lround(x.y()) + b,
                           k = std::lround(x.z()) + c;
        if (!pieces.Inside(i, j, k) || pieces.Labels[pieces.Index(i, j, k)] != 0)
        {
          continue;
        }
        const std::int64_t v = static_cast<std::int64_t>(pieces.Index(i, j, k));
        const double value = volume->GetScalarComponentAsDouble(
          static_cast<int>(i), static_cast<int>(j), static_cast<int>(k), 0);
        if ((pieces.Position(v) - centre).norm() <= radius && value < darkest)
        {
          darkest = value;
          best = v;
        }
      }
  return best;
}

/// The second front's parameters across the gap from `a` to `b` (voxels of the two pieces): its
/// bubbles at both and at the darkest voxel of the gap when that is in the raised band.
SegmentationParameters BridgeParameters(vtkImageData* volume,
  const SegmentationParameters& parameters, const MaskPieces& pieces, const Eigen::Vector3d& a,
  const Eigen::Vector3d& b)
{
  const ImageGeometry& g = pieces.Geometry;
  SegmentationParameters bridge = parameters;
  const bool threshold = bridge.Mode == "threshold" && bridge.SpeedImage.empty();
  if (threshold)
  {
    bridge.ThresholdUpper = std::max(parameters.ThresholdUpper, JoinUpperHU);
  }
  const double voxel = std::max({ g.Spacing[0], g.Spacing[1], g.Spacing[2] });
  const double radius = 1.5 * voxel;
  bridge.Seeds = { { { a.x(), a.y(), a.z() }, radius }, { { b.x(), b.y(), b.z() }, radius } };
  const std::int64_t dark = DarkestNear(volume, pieces, 0.5 * (a + b), 0.5 * (a - b).norm());
  if (dark >= 0)
  {
    const Eigen::Vector3d p = pieces.Position(dark);
    const auto& n = g.Size;
    const double value = volume->GetScalarComponentAsDouble(static_cast<int>(dark % n[0]),
      static_cast<int>((dark / n[0]) % n[1]), static_cast<int>(dark / (std::int64_t(n[0]) * n[1])),
      0);
    if (!threshold || value < bridge.ThresholdUpper)
    {
      bridge.Seeds.push_back({ { p.x(), p.y(), p.z() }, radius });
    }
  }
  bridge.Curvature = 0.0;
  bridge.RegionSigma = std::min(parameters.RegionSigma, 0.3);
  bridge.Roi = BoxAround(g, a, b, std::max(10.0, 0.5 * (a - b).norm()));
  bridge.RoiGrow = false;
  // Its bubbles are a voxel each and its box small: it runs its iterations out (the convergence
  // rules would stop a front that grows a voxel at a time).
  bridge.Iterations = std::min(parameters.Iterations, 1000);
  bridge.RmsThreshold = 0.0;
  bridge.VolumeTolerance = 0.0;
  bridge.ResampleMm = 0.0;
  bridge.PartialVolume = false;
  bridge.MaximumVolumeMl = 0.0;
  bridge.JoinGapMm = 0.0;
  return bridge;
}

/// The union of `result` and `bridge` (masks on the same grid): inside either, the level set the
/// lower of the two. Two fronts that meet in a channel a voxel or two across stop a voxel apart
/// (the sparse field's layers of both claim the voxel between them): in the bridge's box, a voxel
/// in its band (threshold speed) between two inside voxels along an axis is inside too. Returns
/// the voxels added.
long long Unite(SegmentationResult& result, const SegmentationResult& bridge, vtkImageData* volume,
  const SegmentationParameters& band)
{
  auto* mask = static_cast<unsigned char*>(result.Mask->GetScalarPointer());
  auto* ls = static_cast<float*>(result.LevelSet->GetScalarPointer());
  const auto* m = static_cast<const unsigned char*>(bridge.Mask->GetScalarPointer());
  const auto* l = static_cast<const float*>(bridge.LevelSet->GetScalarPointer());
  long long added = 0;
  for (vtkIdType v = 0, n = result.Mask->GetNumberOfPoints(); v < n; ++v)
  {
    added += m[v] && !mask[v];
    mask[v] = mask[v] || m[v];
    ls[v] = std::min(ls[v], l[v]);
  }
  if (band.Mode != "threshold" || !band.SpeedImage.empty() || !band.Roi)
  {
    return added;
  }
  int n[3];
  result.Mask->GetDimensions(n);
  const std::int64_t step[3] = { 1, n[0], std::int64_t(n[0]) * n[1] };
  const std::array<int, 6>& box = *band.Roi;
  for (int k = std::max(box[2], 1); k <= std::min(box[5], n[2] - 2); ++k)
    for (int j = std::max(box[1], 1); j <= std::min(box[4], n[1] - 2); ++j)
      for (int i = std::max(box[0], 1); i <= std::min(box[3], n[0] - 2); ++i)
      {
        const std::int64_t v = i + step[1] * j + step[2] * k;
        const double value = volume->GetScalarComponentAsDouble(i, j, k, 0);
        if (mask[v] || value < band.ThresholdLower || value > band.ThresholdUpper)
        {
          continue;
        }
        for (const std::int64_t s : step)
        {
          if (m[v - s] && m[v + s])
          {
            mask[v] = 1;
            ls[v] = std::min(ls[v], -0.5f);
            ++added;
            break;
          }
        }
      }
  return added;
}

/// `mask` eroded by one voxel (a voxel stays when its six neighbours are inside too): a stretch
/// one or two voxels thick, which a route through the lumen's surface may not pass, breaks it.
vtkSmartPointer<vtkImageData> Eroded(vtkImageData* mask)
{
  auto eroded = vtkSmartPointer<vtkImageData>::New();
  eroded->DeepCopy(mask);
  int n[3];
  mask->GetDimensions(n);
  const auto* in = static_cast<const unsigned char*>(mask->GetScalarPointer());
  auto* out = static_cast<unsigned char*>(eroded->GetScalarPointer());
  const std::int64_t sx = 1, sy = n[0], sz = std::int64_t(n[0]) * n[1];
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i)
      {
        const std::int64_t v = i + sy * j + sz * k;
        const bool border =
          i == 0 || j == 0 || k == 0 || i + 1 == n[0] || j + 1 == n[1] || k + 1 == n[2];
        out[v] = in[v] && !border && in[v - sx] && in[v + sx] && in[v - sy] && in[v + sy] &&
            in[v - sz] && in[v + sz]
          ? 1
          : 0;
      }
  return eroded;
}

/// Where two of the pieces the seeds lie in come nearest: `a` in the first seed's piece, `b` in
/// another. `Neck`: the pieces are one in the mask but apart once it is eroded (a channel a voxel
/// or two thick joins them).
struct Gap
{
  Eigen::Vector3d A, B;
  int MaskPieces = 0;
  bool Neck = false;
};

/// The nearest gap between the pieces the seeds lie in, first in the mask, then in the mask
/// eroded by a voxel; none when the seeds lie in one piece of both, or no two are within
/// `reach` mm. Gaps whose middle is within a voxel of one in `tried` are passed over.
std::optional<Gap> FindGap(vtkImageData* mask, const std::vector<Seed>& seeds, double reach,
  const std::vector<Eigen::Vector3d>& tried, const Progress& progress)
{
  for (const bool neck : { false, true })
  {
    const MaskPieces pieces(neck ? Eroded(mask).Get() : mask);
    std::set<int> seeded;
    for (const Seed& seed : seeds)
    {
      const int piece = pieces.At(Eigen::Vector3d(seed.Point.data()));
      if (piece != 0)
      {
        seeded.insert(piece);
      }
    }
    const int first = pieces.At(Eigen::Vector3d(seeds.front().Point.data()));
    if (seeded.size() < 2 || first == 0)
    {
      continue;
    }
    // A gap tried before counts as crossed: the search goes on from the piece beyond it.
    std::set<int> joined{ first };
    std::set<int> wanted = seeded;
    wanted.erase(first);
    const double voxel = std::max(
      { pieces.Geometry.Spacing[0], pieces.Geometry.Spacing[1], pieces.Geometry.Spacing[2] });
    while (!wanted.empty())
    {
      const auto [from, to] = NearestAcross(
        pieces, joined, wanted, reach, progress.Sub(neck ? 0.5 : 0.0, neck ? 1.0 : 0.5));
      if (from < 0)
      {
        if (!neck)
        {
          log::Warning("segmentation: the seeds lie in " + std::to_string(seeded.size()) +
            " pieces of the lumen, more than join_gap_mm (" + Number(reach) +
            " mm) apart; add a seed where the front stopped");
          return std::nullopt;
        }
        break;
      }
      const Gap gap{ pieces.Position(from), pieces.Position(to), static_cast<int>(seeded.size()),
        neck };
      const bool again = std::any_of(tried.begin(), tried.end(),
        [&](const Eigen::Vector3d& t)
        { return (t - 0.5 * (gap.A + gap.B)).norm() <= 2.0 * voxel; });
      if (!again)
      {
        return gap;
      }
      const int beyond = pieces.Labels[static_cast<std::size_t>(to)];
      joined.insert(beyond);
      wanted.erase(beyond);
    }
  }
  return std::nullopt;
}

/// Joins the pieces the seeds lie in to the first seed's (see the file's comment).
void JoinMaskPieces(vtkImageData* volume, const SegmentationParameters& parameters,
  SegmentationResult& result, const Progress& progress, const RunOptions& options)
{
  SegmentationStatistics& stats = result.Statistics;
  const ImageGeometry g = io::GetGeometry(result.Mask);
  const double voxelMl = g.Spacing[0] * g.Spacing[1] * g.Spacing[2] / 1000.0;
  std::vector<Eigen::Vector3d> tried;
  for (int join = 0; join < MaximumJoins; ++join)
  {
    const Progress step = progress.Sub(
      static_cast<double>(join) / MaximumJoins, static_cast<double>(join + 1) / MaximumJoins);
    const std::optional<Gap> gap =
      FindGap(result.Mask, parameters.Seeds, parameters.JoinGapMm, tried, step.Sub(0.0, 0.2));
    if (!gap)
    {
      return;
    }
    const Eigen::Vector3d middle = 0.5 * (gap->A + gap->B);
    tried.push_back(middle);
    const std::string where = "the " + Number((gap->A - gap->B).norm()) + " mm " +
      (gap->Neck ? "channel a voxel or two thick" : "gap") + " between two of the " +
      std::to_string(gap->MaskPieces) + " pieces of the lumen the seeds lie in, near " +
      Point(middle) + " (a narrow or collapsed stretch)";
    SegmentationResult bridge;
    const SegmentationParameters bridgeParameters =
      BridgeParameters(volume, parameters, MaskPieces(result.Mask), gap->A, gap->B);
    try
    {
      bridge = detail::SegmentWithoutJoining(volume, bridgeParameters, step.Sub(0.2, 1.0), options);
    }
    catch (const CancelledError&)
    {
      throw;
    }
    catch (const Error& error)
    {
      log::Warning(
        "segmentation: a second front across " + where + " failed (" + error.what() + ")");
      return;
    }
    SegmentationResult joined = result;
    joined.Mask = vtkSmartPointer<vtkImageData>::New();
    joined.Mask->DeepCopy(result.Mask);
    joined.LevelSet = vtkSmartPointer<vtkImageData>::New();
    joined.LevelSet->DeepCopy(result.LevelSet);
    const long long added = Unite(joined, bridge, volume, bridgeParameters);
    const MaskPieces after(joined.Mask);
    if (added == 0 || after.At(gap->A) == 0 || after.At(gap->A) != after.At(gap->B))
    {
      log::Warning("segmentation: a second front did not cross " + where +
        "; add a seed there with a lower --curvature, a higher --upper and a smaller "
        "--region-sigma");
      continue;
    }
    result.Mask = joined.Mask;
    result.LevelSet = joined.LevelSet;
    stats.Voxels += added;
    stats.VolumeMl = stats.Voxels * voxelMl;
    stats.Joins.push_back(
      { { middle.x(), middle.y(), middle.z() }, (gap->A - gap->B).norm(), added * voxelMl });
    log::Warning("segmentation: a second front crossed " + where + ", adding " +
      std::to_string(added) + " voxels");
  }
}

} // namespace

SegmentationResult Segment(vtkImageData* volume, const SegmentationParameters& parameters,
  const Progress& progress, const RunOptions& options)
{
  const bool join =
    parameters.JoinGapMm > 0.0 && !parameters.UsesEdgeSpeed() && parameters.Seeds.size() > 1;
  SegmentationResult result = detail::SegmentWithoutJoining(
    volume, parameters, join ? progress.Sub(0.0, 0.9) : progress, options);
  if (join)
  {
    JoinMaskPieces(volume, parameters, result, progress.Sub(0.9, 1.0), options);
    progress.Report(1.0);
  }
  return result;
}

} // namespace segmentation
} // namespace lumen
