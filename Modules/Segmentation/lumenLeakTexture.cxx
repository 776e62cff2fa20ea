// The texture rule's map (lumenLeakTexture.h): the lumen learned from the bubbles, then the
// voxels unlike it, then their share of each voxel's neighbourhood by running sums.
#include "lumenLeakTexture.h"

#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace lumen
{
namespace segmentation
{
namespace detail
{
namespace
{
/// The neighbourhood reaches at most this many voxels each side along an axis (15^3 voxels fit
/// the counts' 16 bits).
constexpr int MaximumReach = 7;

/// The voxel loops report progress every this many voxels (a few milliseconds of work).
constexpr size_t ReportEvery = size_t(1) << 20;

/// The voxels' intensities (the mean of their components).
std::vector<float> Intensities(vtkImageData* image, const Progress& progress = {})
{
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  const size_t n = static_cast<size_t>(scalars->GetNumberOfTuples());
  const int components = scalars->GetNumberOfComponents();
  std::vector<float> out(n, 0.0f);
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro({
      const auto* v = static_cast<const VTK_TT*>(scalars->GetVoidPointer(0));
      for (size_t i = 0; i < n; ++i)
      {
        if (i % ReportEvery == 0)
        {
          progress.Report(static_cast<double>(i) / n);
        }
        double sum = 0.0;
        for (int c = 0; c < components; ++c)
        {
          sum += static_cast<double>(v[i * components + c]);
        }
        out[i] = static_cast<float>(sum / components);
      }
    });
    default:
      break;
  }
  return out;
}

double Median(std::vector<double> v)
{
  const auto middle = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), middle, v.end());
  return *middle;
}

LumenIntensity Learn(const std::vector<float>& value, const ImageGeometry& g, const Seed& seed)
{
  std::vector<double> inside;
  const size_t nx = g.Size[0], ny = g.Size[1];
  {
    const Eigen::Vector3d centre(seed.Point[0], seed.Point[1], seed.Point[2]);
    const Eigen::Vector3d c = g.PhysicalToIndex(centre);
    std::array<int, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a)
    {
      const int reach = 1 + static_cast<int>(std::ceil(seed.Radius / g.Spacing[a]));
      lo[a] = std::max(0, static_cast<int>(std::floor(c[a])) - reach);
      hi[a] = std::min(g.Size[a] - 1, static_cast<int>(std::ceil(c[a])) + reach);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
    {
      for (int j = lo[1]; j <= hi[1]; ++j)
      {
        for (int i = lo[0]; i <= hi[0]; ++i)
        {
          if ((g.IndexToPhysical(Eigen::Vector3d(i, j, k)) - centre).squaredNorm() <=
            seed.Radius * seed.Radius)
          {
            inside.push_back(value[i + nx * (j + ny * static_cast<size_t>(k))]);
          }
        }
      }
    }
    const Eigen::Vector3d nearest(std::round(c[0]), std::round(c[1]), std::round(c[2]));
    if (inside.empty() && g.ContainsIndex(nearest))
    {
      inside.push_back(value[static_cast<size_t>(nearest[0]) +
        nx * (static_cast<size_t>(nearest[1]) + ny * static_cast<size_t>(nearest[2]))]);
    }
  }
  LumenIntensity lumen;
  lumen.Voxels = static_cast<long long>(inside.size());
  if (inside.empty())
  {
    return lumen;
  }
  lumen.Median = Median(inside);
  for (double& v : inside)
  {
    v = std::abs(v - lumen.Median);
  }
  const auto [lowest, highest] = std::minmax_element(value.begin(), value.end());
  lumen.Spread = std::max(1.4826 * Median(inside), 1e-3 * (*highest - *lowest));
  return lumen;
}

/// Sums of `v` over the window of `reach` voxels each side along axis `a` (cut at the grid's
/// ends), through `work`. The grid is seen as outer x length x inner voxels, so the running sums
/// of a slab go along contiguous rows.
void WindowSums(std::vector<std::uint16_t>& v, std::vector<std::uint16_t>& work,
  const std::array<int, 3>& n, int a, int reach, const Progress& progress)
{
  size_t done = 0, report = 0;
  size_t inner = 1, outer = 1;
  for (int b = 0; b < 3; ++b)
  {
    (b < a ? inner : outer) *= b == a ? 1 : static_cast<size_t>(n[b]);
  }
  const size_t length = n[a];
  std::vector<std::uint32_t> sum(inner);
  for (size_t o = 0; o < outer; ++o)
  {
    const size_t slab = o * length * inner;
    std::fill(sum.begin(), sum.end(), 0u);
    for (size_t t = 0; t < std::min<size_t>(reach, length); ++t)
    {
      for (size_t x = 0; x < inner; ++x)
      {
        sum[x] += v[slab + t * inner + x];
      }
    }
    for (size_t t = 0; t < length; ++t)
    {
      if ((done += inner) >= report)
      {
        progress.Report(static_cast<double>(done) / v.size());
        report = done + ReportEvery;
      }
      const size_t ahead = t + reach, behind = t - reach - 1;
      for (size_t x = 0; x < inner; ++x)
      {
        if (ahead < length)
        {
          sum[x] += v[slab + ahead * inner + x];
        }
        if (t > static_cast<size_t>(reach))
        {
          sum[x] -= v[slab + behind * inner + x];
        }
        work[slab + t * inner + x] = static_cast<std::uint16_t>(sum[x]);
      }
    }
  }
  v.swap(work);
}
} // namespace

LumenIntensity LearnLumen(vtkImageData* region, const Seed& seed)
{
  return Learn(Intensities(region), io::GetGeometry(region), seed);
}

TextureMap MapTexture(vtkImageData* region, vtkImageData* speed, const std::vector<Seed>& seeds,
  double leakTexture, const Progress& progress)
{
  const ImageGeometry g = io::GetGeometry(region);
  const std::vector<float> value = Intensities(region, progress.Sub(0.0, 0.0));
  TextureMap map;
  if (static_cast<size_t>(speed->GetNumberOfPoints()) != value.size())
  {
    return map; // not the region's grid: no rule rather than a wrong one
  }
  for (const Seed& seed : seeds)
  {
    const LumenIntensity lumen = Learn(value, g, seed);
    if (lumen.Voxels > 0)
    {
      map.Lumen.push_back(lumen);
    }
  }
  if (map.Lumen.empty())
  {
    return map;
  }
  std::array<int, 3> reach{};
  for (int a = 0; a < 3; ++a)
  {
    reach[a] =
      std::clamp(static_cast<int>(std::lround(TextureRadiusMm / g.Spacing[a])), 1, MaximumReach);
  }
  const double ball = 4.0 / 3.0 * 3.141592653589793 * std::pow(TextureRadiusMm, 3);
  map.BallVoxels =
    std::max<long long>(1, std::llround(ball / (g.Spacing[0] * g.Spacing[1] * g.Spacing[2])));
  const float* s = static_cast<const float*>(speed->GetScalarPointer());
  const size_t n = value.size();
  std::vector<std::uint16_t> unlike(n), work(n);
  for (size_t i = 0; i < n; ++i)
  {
    if (i % ReportEvery == 0)
    {
      progress.Report(0.2 * i / n);
    }
    unlike[i] = s[i] > 0.0f &&
        std::all_of(map.Lumen.begin(), map.Lumen.end(),
          [&](const LumenIntensity& lumen)
          { return std::abs(value[i] - lumen.Median) > leakTexture * lumen.Spread; })
      ? 1
      : 0;
  }
  for (int a = 0; a < 3; ++a)
  {
    WindowSums(unlike, work, g.Size, a, reach[a], progress.Sub(0.2 + 0.2 * a, 0.4 + 0.2 * a));
  }
  // Most of the neighbourhood: more than half of its voxels inside the grid.
  auto count = [](int t, int length, int r)
  { return std::min(t + r, length - 1) - std::max(t - r, 0) + 1; };
  map.Parenchyma.assign(n, 0);
  size_t i = 0;
  for (int k = 0; k < g.Size[2]; ++k)
  {
    progress.Report(0.8 + 0.2 * k / g.Size[2]);
    const int ck = count(k, g.Size[2], reach[2]);
    for (int j = 0; j < g.Size[1]; ++j)
    {
      const int cjk = ck * count(j, g.Size[1], reach[1]);
      for (int x = 0; x < g.Size[0]; ++x, ++i)
      {
        map.Parenchyma[i] = 2 * unlike[i] > cjk * count(x, g.Size[0], reach[0]) ? 1 : 0;
      }
    }
  }
  progress.Report(1.0);
  return map;
}

} // namespace detail
} // namespace segmentation
} // namespace lumen
