// Internal to Lumen::Texture: the distortion statistics of the lapped texture mapping (mean and
// 95th percentile of each triangle's area and angle distortion, per patch and over the mesh).
#ifndef lumenLappedTextureStatistics_h
#define lumenLappedTextureStatistics_h

#include "lumenLappedTexture.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace lumen
{
namespace texture
{
namespace detail
{

/// Mean and 95th percentile of v (reordered).
void MeanP95(std::vector<float>& v, double& mean, double& p95);

/// A float's bits as an unsigned key in the same order (for non-NaN values).
inline std::uint32_t OrderedKey(float f)
{
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof(u));
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

/// The histograms of MeanP95FromHistogram count the keys by their top 16 bits.
constexpr size_t KeyBuckets = 65536;

/// Mean and 95th percentile of the values of v that are not NaN, v left as it is: for a large v
/// a histogram of the keys' top 16 bits finds the bucket holding the k-th value, then only that
/// bucket is selected in. The same value as nth_element.
void MeanP95OfFinite(const std::vector<float>& v, double& mean, double& p95,
  std::vector<std::uint32_t>& histogram, std::vector<float>& bucket);

/// MeanP95OfFinite from its first pass made already: the count and sum of v's values that are
/// not NaN and their histogram (KeyBuckets entries) by the top 16 bits of their keys.
void MeanP95FromHistogram(const std::vector<float>& v, const std::vector<std::uint32_t>& histogram,
  size_t count, double sum, double& mean, double& p95, std::vector<float>& bucket);

/// The distortion summary of a set of triangles' area and angle distortions (reordered).
DistortionStats Summarise(std::vector<float>& area, std::vector<float>& angle);

} // namespace detail
} // namespace texture
} // namespace lumen

#endif
