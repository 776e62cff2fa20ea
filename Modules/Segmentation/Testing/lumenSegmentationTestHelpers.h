// Helpers of the segmentation tests on real and phantom data: seeds derived reproducibly from a
// reference mask (its deepest points by a chamfer distance transform), and the airway checks
// (axial cross-sections below the carina, the lung-parenchyma leak rule).
#ifndef lumenSegmentationTestHelpers_h
#define lumenSegmentationTestHelpers_h

#include "lumenError.h"
#include "lumenGeometry.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace lumen
{
namespace test
{

/// Voxel flags of a scalar image: value > 0.5 (a mask), or a predicate on the value.
inline std::vector<unsigned char> Flags(
  vtkImageData* image, const std::function<bool(double)>& inside = [](double v) { return v > 0.5; })
{
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  std::vector<unsigned char> flags(static_cast<size_t>(scalars->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
  {
    flags[static_cast<size_t>(i)] = inside(scalars->GetComponent(i, 0)) ? 1 : 0;
  }
  return flags;
}

/// Distance (mm) of every flagged voxel to the nearest unflagged one (or the grid's outside), by a
/// two-pass 26-neighbour chamfer transform with the offsets' true lengths (at most ~8 % long).
inline std::vector<float> ChamferDistance(
  const std::vector<unsigned char>& flags, const ImageGeometry& g)
{
  const int nx = g.Size[0], ny = g.Size[1], nz = g.Size[2];
  std::vector<float> d(flags.size());
  for (size_t i = 0; i < flags.size(); ++i)
  {
    d[i] = flags[i] ? std::numeric_limits<float>::max() : 0.0f;
  }
  auto pass = [&](int sign)
  {
    for (int kk = 0; kk < nz; ++kk)
      for (int jj = 0; jj < ny; ++jj)
        for (int ii = 0; ii < nx; ++ii)
        {
          const int i = sign > 0 ? ii : nx - 1 - ii;
          const int j = sign > 0 ? jj : ny - 1 - jj;
          const int k = sign > 0 ? kk : nz - 1 - kk;
          const size_t at = i + static_cast<size_t>(nx) * (j + static_cast<size_t>(ny) * k);
          if (!flags[at])
          {
            continue;
          }
          float best = d[at];
          // The 13 neighbours already visited in this pass's order.
          for (int dk = -1; dk <= 0; ++dk)
            for (int dj = -1; dj <= 1; ++dj)
              for (int di = -1; di <= 1; ++di)
              {
                if (dk == 0 && (dj > 0 || (dj == 0 && di >= 0)))
                {
                  continue;
                }
                const int x = i + sign * di, y = j + sign * dj, z = k + sign * dk;
                const double step = std::sqrt(std::pow(di * g.Spacing[0], 2) +
                  std::pow(dj * g.Spacing[1], 2) + std::pow(dk * g.Spacing[2], 2));
                const bool outsideGrid = x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz;
                const float there = outsideGrid
                  ? 0.0f
                  : d[x + static_cast<size_t>(nx) * (y + static_cast<size_t>(ny) * z)];
                best = std::min(best, static_cast<float>(there + step));
              }
          d[at] = best;
        }
  };
  pass(1);
  pass(-1);
  return d;
}

/// Up to `count` seeds at the deepest flagged voxels, each at least `separation` mm from the
/// others, with radius min(maxRadius, half its depth).
inline std::vector<segmentation::Seed> DeepestSeeds(const std::vector<unsigned char>& flags,
  const ImageGeometry& g, int count, double separation, double maxRadius)
{
  const std::vector<float> d = ChamferDistance(flags, g);
  std::vector<size_t> order;
  for (size_t i = 0; i < d.size(); ++i)
  {
    if (d[i] > 0.0f)
    {
      order.push_back(i);
    }
  }
  std::sort(order.begin(), order.end(),
    [&](size_t a, size_t b) { return d[a] > d[b] || (d[a] == d[b] && a < b); });
  std::vector<segmentation::Seed> seeds;
  for (size_t at : order)
  {
    if (static_cast<int>(seeds.size()) >= count)
    {
      break;
    }
    const Eigen::Vector3d index(static_cast<double>(at % g.Size[0]),
      static_cast<double>((at / g.Size[0]) % g.Size[1]),
      static_cast<double>(at / (static_cast<size_t>(g.Size[0]) * g.Size[1])));
    const Eigen::Vector3d x = g.IndexToPhysical(index);
    bool farEnough = true;
    for (const segmentation::Seed& s : seeds)
    {
      farEnough =
        farEnough && (x - Eigen::Vector3d(s.Point[0], s.Point[1], s.Point[2])).norm() >= separation;
    }
    if (farEnough)
    {
      seeds.push_back({ { x[0], x[1], x[2] }, std::min(maxRadius, 0.5 * d[at]) });
    }
  }
  return seeds;
}

/// Fraction of the flagged voxels that the mask holds.
inline double Coverage(vtkImageData* mask, const std::vector<unsigned char>& flags)
{
  const std::vector<unsigned char> m = Flags(mask);
  long long n = 0, in = 0;
  for (size_t i = 0; i < flags.size(); ++i)
  {
    n += flags[i];
    in += flags[i] && m[i] ? 1 : 0;
  }
  return n > 0 ? static_cast<double>(in) / n : 0.0;
}

/// Voxels of a sheet missing from the mask: truth voxels outside the mask that have mask voxels
/// within `reach` voxels on both sides along `axis` (0, 1, 2) - the membrane a front leaves where
/// two fronts stop short of each other.
inline long long SheetVoxels(const std::vector<unsigned char>& mask,
  const std::vector<unsigned char>& truth, const std::array<int, 3>& size, int axis, int reach)
{
  const long long stride[3] = { 1, size[0], static_cast<long long>(size[0]) * size[1] };
  long long count = 0;
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i)
      {
        const int ijk[3] = { i, j, k };
        const long long v = i + j * stride[1] + k * stride[2];
        if (!truth[v] || mask[v])
        {
          continue;
        }
        bool sides[2] = { false, false };
        for (int d = 1; d <= reach; ++d)
        {
          for (int side = 0; side < 2; ++side)
          {
            const int t = ijk[axis] + (side == 0 ? -d : d);
            if (t >= 0 && t < size[axis] && mask[v + (t - ijk[axis]) * stride[axis]])
            {
              sides[side] = true;
            }
          }
        }
        count += sides[0] && sides[1] ? 1 : 0;
      }
  return count;
}

/// One 8-connected piece of a mask in an axial slice.
struct SliceComponent
{
  double AreaMm2 = 0.0;
  Eigen::Vector3d Centroid{ 0.0, 0.0, 0.0 }; ///< mm
};

/// The 8-connected pieces of slice k of a mask (flags on the image's grid), largest first.
inline std::vector<SliceComponent> SliceComponents(
  const std::vector<unsigned char>& mask, const ImageGeometry& g, int k)
{
  const int nx = g.Size[0], ny = g.Size[1];
  const size_t offset = static_cast<size_t>(k) * nx * ny;
  std::vector<int> label(static_cast<size_t>(nx) * ny, -1);
  std::vector<SliceComponent> pieces;
  std::vector<int> stack;
  for (int start = 0; start < nx * ny; ++start)
  {
    if (!mask[offset + start] || label[start] >= 0)
    {
      continue;
    }
    const int id = static_cast<int>(pieces.size());
    SliceComponent piece;
    Eigen::Vector3d sum(0.0, 0.0, 0.0);
    long long n = 0;
    stack.assign(1, start);
    label[start] = id;
    while (!stack.empty())
    {
      const int at = stack.back();
      stack.pop_back();
      const int i = at % nx, j = at / nx;
      sum += g.IndexToPhysical(Eigen::Vector3d(i, j, k));
      ++n;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
        {
          const int x = i + di, y = j + dj;
          if (x < 0 || y < 0 || x >= nx || y >= ny)
          {
            continue;
          }
          const int next = x + nx * y;
          if (mask[offset + next] && label[next] < 0)
          {
            label[next] = id;
            stack.push_back(next);
          }
        }
    }
    piece.AreaMm2 = n * g.Spacing[0] * g.Spacing[1];
    piece.Centroid = sum / static_cast<double>(n);
    pieces.push_back(piece);
  }
  std::sort(pieces.begin(), pieces.end(),
    [](const SliceComponent& a, const SliceComponent& b) { return a.AreaMm2 > b.AreaMm2; });
  return pieces;
}

/// Mask voxels whose ball of `radius` mm is mostly (> half) in [low, high]: the airway test's
/// lung-parenchyma rule (airway lumen is surrounded by its own air and wall, parenchyma only
/// after a leak).
inline long long VoxelsMostlyInRange(vtkImageData* volume, const std::vector<unsigned char>& mask,
  const ImageGeometry& g, double radius, double low, double high,
  std::vector<long long>* perSlice = nullptr)
{
  if (perSlice)
  {
    perSlice->assign(g.Size[2], 0);
  }
  vtkDataArray* values = volume->GetPointData()->GetScalars();
  int reach[3];
  for (int a = 0; a < 3; ++a)
  {
    reach[a] = static_cast<int>(radius / g.Spacing[a]);
  }
  long long count = 0;
  for (int k = 0; k < g.Size[2]; ++k)
    for (int j = 0; j < g.Size[1]; ++j)
      for (int i = 0; i < g.Size[0]; ++i)
      {
        if (!mask[i + static_cast<size_t>(g.Size[0]) * (j + static_cast<size_t>(g.Size[1]) * k)])
        {
          continue;
        }
        long long n = 0, in = 0;
        for (int dk = -reach[2]; dk <= reach[2]; ++dk)
          for (int dj = -reach[1]; dj <= reach[1]; ++dj)
            for (int di = -reach[0]; di <= reach[0]; ++di)
            {
              const int x = i + di, y = j + dj, z = k + dk;
              if (x < 0 || y < 0 || z < 0 || x >= g.Size[0] || y >= g.Size[1] || z >= g.Size[2])
              {
                continue;
              }
              const double dx = di * g.Spacing[0], dy = dj * g.Spacing[1], dz = dk * g.Spacing[2];
              if (dx * dx + dy * dy + dz * dz > radius * radius)
              {
                continue;
              }
              const double v = values->GetComponent(
                x + static_cast<vtkIdType>(g.Size[0]) * (y + static_cast<vtkIdType>(g.Size[1]) * z),
                0);
              ++n;
              in += (v >= low && v <= high) ? 1 : 0;
            }
        count += (2 * in > n) ? 1 : 0;
        if (perSlice && 2 * in > n)
        {
          ++(*perSlice)[k];
        }
      }
  return count;
}

/// A probability map made from a mask, standing in for a learned model's organ probability
/// map: the mask (0/1) blurred by a Gaussian of `sigmaMm` (separable, per axis in voxels of
/// that axis), plus uniform noise in [-noise, noise] from a fixed seed (a hand-rolled generator,
/// so the map is the same on every standard library), clamped to [0, 1]. Float, the mask's grid.
inline vtkSmartPointer<vtkImageData> ProbabilityMap(
  vtkImageData* mask, double sigmaMm, double noise, unsigned int seed = 1)
{
  const ImageGeometry g = io::GetGeometry(mask);
  const std::vector<unsigned char> flags = Flags(mask);
  std::vector<float> values(flags.begin(), flags.end());
  const size_t stride[3] = { 1, static_cast<size_t>(g.Size[0]),
    static_cast<size_t>(g.Size[0]) * static_cast<size_t>(g.Size[1]) };
  std::vector<float> line;
  for (int axis = 0; axis < 3 && sigmaMm > 0.0; ++axis)
  {
    const double sigma = sigmaMm / g.Spacing[axis];
    const int radius = static_cast<int>(std::ceil(3.0 * sigma));
    std::vector<double> kernel(2 * radius + 1);
    double sum = 0.0;
    for (int t = -radius; t <= radius; ++t)
    {
      sum += kernel[t + radius] = std::exp(-0.5 * t * t / (sigma * sigma));
    }
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    const int n = g.Size[axis];
    line.resize(n);
    for (int u = 0; u < g.Size[a1]; ++u)
    {
      for (int v = 0; v < g.Size[a2]; ++v)
      {
        const size_t base = u * stride[a1] + v * stride[a2];
        for (int t = 0; t < n; ++t)
        {
          line[t] = values[base + t * stride[axis]];
        }
        for (int t = 0; t < n; ++t)
        {
          double acc = 0.0;
          for (int k = -radius; k <= radius; ++k)
          {
            acc += kernel[k + radius] * line[std::clamp(t + k, 0, n - 1)];
          }
          values[base + t * stride[axis]] = static_cast<float>(acc / sum);
        }
      }
    }
  }
  auto map = vtkSmartPointer<vtkImageData>::New();
  map->SetDimensions(g.Size.data());
  io::SetGeometry(map, g);
  map->AllocateScalars(VTK_FLOAT, 1);
  float* out = static_cast<float*>(map->GetScalarPointer());
  std::uint32_t state = seed * 2654435761u + 1u;
  for (size_t i = 0; i < values.size(); ++i)
  {
    // xorshift32: the same numbers everywhere.
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    const double u = (state >> 8) / 16777216.0; // [0, 1)
    out[i] = static_cast<float>(std::clamp(values[i] + noise * (2.0 * u - 1.0), 0.0, 1.0));
  }
  return map;
}

/// Segment(volume, p) with on_leak "fail" must be an error of one line that names each of
/// `names` (the parameters to change).
inline void ExpectLeakIsAnError(vtkImageData* volume, segmentation::SegmentationParameters p,
  const std::vector<std::string>& names)
{
  p.OnLeak = "fail";
  try
  {
    segmentation::Segment(volume, p);
    ADD_FAILURE() << "a leak with on_leak 'fail' was a success";
  }
  catch (const Error& e)
  {
    const std::string message = e.what();
    for (const std::string& name : names)
    {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

} // namespace test
} // namespace lumen

#endif
