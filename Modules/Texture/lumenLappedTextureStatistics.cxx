#include "lumenLappedTextureStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lumen
{
namespace texture
{
namespace detail
{

void MeanP95(std::vector<float>& v, double& mean, double& p95)
{
  const size_t n = v.size();
  const size_t k = std::min(n - 1, static_cast<size_t>(std::ceil(0.95 * n)) - 1);
  // The k-th smallest is the smallest of the m = n - k largest. For a patch (m is 1 to 20):
  // the largest of each of m blocks are m values, so the m-th largest is at least the least of
  // them. Only the values from there on (a few more than m) are kept, and a small sorted array
  // of the largest of those finds it, without the unpredictable insertions of keeping the m
  // largest of all the values as they come.
  const size_t m = n - k;
  constexpr size_t MaximumM = 64; // patches of up to about 1,260 triangles
  if (m > MaximumM)
  {
    double sum = 0.0;
    for (float x : v)
    {
      sum += x;
    }
    mean = sum / static_cast<double>(n);
    std::nth_element(v.begin(), v.begin() + k, v.end());
    p95 = v[k];
    return;
  }
  float* const x = v.data();
  float bound = std::numeric_limits<float>::infinity();
  const size_t block = n / m;
  for (size_t b = 0; b < m; ++b)
  {
    // Four running maxima: one would be a chain of dependent comparisons.
    const float lowest = -std::numeric_limits<float>::infinity();
    float largest[4] = { lowest, lowest, lowest, lowest };
    size_t j = b * block;
    const size_t end = j + block;
    for (; j + 4 <= end; j += 4)
    {
      for (int lane = 0; lane < 4; ++lane)
      {
        largest[lane] = x[j + lane] > largest[lane] ? x[j + lane] : largest[lane];
      }
    }
    for (; j < end; ++j)
    {
      largest[0] = x[j] > largest[0] ? x[j] : largest[0];
    }
    for (int lane = 1; lane < 4; ++lane)
    {
      largest[0] = largest[lane] > largest[0] ? largest[lane] : largest[0];
    }
    bound = largest[0] < bound ? largest[0] : bound;
  }
  // The sum (in two parts, which do not wait on each other) and the values kept, compacted in
  // place without a branch, in one pass.
  double sums[2] = { 0.0, 0.0 };
  size_t kept = 0;
  size_t j = 0;
  for (; j + 2 <= n; j += 2)
  {
    const float a = x[j], b = x[j + 1];
    sums[0] += a;
    sums[1] += b;
    x[kept] = a;
    kept += a >= bound ? 1 : 0;
    x[kept] = b;
    kept += b >= bound ? 1 : 0;
  }
  for (; j < n; ++j)
  {
    const float a = x[j];
    sums[0] += a;
    x[kept] = a;
    kept += a >= bound ? 1 : 0;
  }
  mean = (sums[0] + sums[1]) / static_cast<double>(n);
  if (kept < m) // fewer only where NaNs are
  {
    p95 = std::numeric_limits<float>::quiet_NaN();
    return;
  }
  float top[MaximumM]; // ascending
  size_t count = 0;
  for (size_t i = 0; i < kept; ++i)
  {
    const float y = x[i];
    if (count < m)
    {
      size_t at = count++;
      for (; at > 0 && top[at - 1] > y; --at)
      {
        top[at] = top[at - 1];
      }
      top[at] = y;
    }
    else if (y > top[0])
    {
      size_t at = 1;
      for (; at < m && top[at] < y; ++at)
      {
        top[at - 1] = top[at];
      }
      top[at - 1] = y;
    }
  }
  p95 = top[0];
}

void MeanP95OfFinite(const std::vector<float>& v, double& mean, double& p95,
  std::vector<std::uint32_t>& histogram, std::vector<float>& bucket)
{
  if (v.size() < 65536)
  {
    bucket.clear();
    for (float x : v)
    {
      if (!std::isnan(x))
      {
        bucket.push_back(x);
      }
    }
    if (bucket.empty())
    {
      mean = p95 = 0.0;
      return;
    }
    MeanP95(bucket, mean, p95);
    return;
  }
  // One pass for the count, the sum and the histogram.
  histogram.assign(KeyBuckets, 0);
  size_t count = 0;
  double sum = 0.0;
  for (float x : v)
  {
    if (!std::isnan(x))
    {
      ++count;
      sum += x;
      ++histogram[OrderedKey(x) >> 16];
    }
  }
  MeanP95FromHistogram(v, histogram, count, sum, mean, p95, bucket);
}

void MeanP95FromHistogram(const std::vector<float>& v, const std::vector<std::uint32_t>& histogram,
  size_t count, double sum, double& mean, double& p95, std::vector<float>& bucket)
{
  if (count == 0)
  {
    mean = p95 = 0.0;
    return;
  }
  mean = sum / static_cast<double>(count);
  const size_t k = std::min(count - 1, static_cast<size_t>(std::ceil(0.95 * count)) - 1);
  size_t below = 0;
  std::uint32_t b = 0;
  while (below + histogram[b] <= k)
  {
    below += histogram[b++];
  }
  bucket.clear();
  for (float x : v)
  {
    if (!std::isnan(x) && OrderedKey(x) >> 16 == b)
    {
      bucket.push_back(x);
    }
  }
  std::nth_element(bucket.begin(), bucket.begin() + (k - below), bucket.end());
  p95 = bucket[k - below];
}

DistortionStats Summarise(std::vector<float>& area, std::vector<float>& angle)
{
  DistortionStats s;
  if (area.empty())
  {
    return s;
  }
  MeanP95(area, s.AreaMean, s.AreaP95);
  MeanP95(angle, s.AngleMean, s.AngleP95);
  return s;
}

} // namespace detail
} // namespace texture
} // namespace lumen
