#include "lumenPartialVolume.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace lumen
{
namespace segmentation
{
namespace detail
{

namespace
{
/// One pass: every voxel on the current front (a face neighbour on the other side) put on the
/// side of the half-way value its raw value lies on. Returns the voxels changed and their sides.
std::vector<std::pair<std::int64_t, unsigned char>> HalfWayPass(vtkDataArray* values,
  const unsigned char* m, const int dims[3], const std::array<int, 6>& box, double lumen,
  double minimumContrast)
{
  const std::int64_t nx = dims[0];
  const std::int64_t nxy = nx * dims[1];
  const auto at = [&](int i, int j, int k) { return i + nx * j + nxy * k; };
  std::vector<std::pair<std::int64_t, unsigned char>> changes;
  const int reach = 2;
  for (int k = std::max(0, box[2] - 1); k <= std::min(dims[2] - 1, box[5] + 1); ++k)
  {
    for (int j = std::max(0, box[1] - 1); j <= std::min(dims[1] - 1, box[4] + 1); ++j)
    {
      for (int i = std::max(0, box[0] - 1); i <= std::min(dims[0] - 1, box[3] + 1); ++i)
      {
        const std::int64_t v = at(i, j, k);
        // On the front: a face neighbour on the other side.
        bool front = false;
        const int step[6][3] = { { -1, 0, 0 }, { 1, 0, 0 }, { 0, -1, 0 }, { 0, 1, 0 }, { 0, 0, -1 },
          { 0, 0, 1 } };
        for (const auto& s : step)
        {
          const int a = i + s[0], b = j + s[1], c = k + s[2];
          if (a >= 0 && b >= 0 && c >= 0 && a < dims[0] && b < dims[1] && c < dims[2] &&
            m[at(a, b, c)] != m[v])
          {
            front = true;
            break;
          }
        }
        if (!front)
        {
          continue;
        }
        double wall = -std::numeric_limits<double>::max();
        for (int c = std::max(0, k - reach); c <= std::min(dims[2] - 1, k + reach); ++c)
        {
          for (int b = std::max(0, j - reach); b <= std::min(dims[1] - 1, j + reach); ++b)
          {
            for (int a = std::max(0, i - reach); a <= std::min(dims[0] - 1, i + reach); ++a)
            {
              if (!m[at(a, b, c)])
              {
                wall = std::max(wall, values->GetComponent(at(a, b, c), 0));
              }
            }
          }
        }
        if (wall - lumen < minimumContrast)
        {
          continue;
        }
        const double halfWay = 0.5 * (lumen + wall);
        const unsigned char in = values->GetComponent(v, 0) < halfWay ? 1 : 0;
        if (in != m[v])
        {
          changes.emplace_back(v, in);
        }
      }
    }
  }
  return changes;
}
} // namespace

PartialVolumeChange MoveFrontToHalfWay(vtkImageData* volume, vtkImageData* mask,
  vtkImageData* levelSet, double minimumContrast, int passes, const Progress& progress)
{
  PartialVolumeChange change;
  int dims[3];
  mask->GetDimensions(dims);
  vtkDataArray* values = volume->GetPointData()->GetScalars();
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  auto* phi = levelSet ? static_cast<float*>(levelSet->GetScalarPointer()) : nullptr;
  const std::int64_t nx = dims[0];
  const std::int64_t nxy = nx * dims[1];
  const auto at = [&](int i, int j, int k) { return i + nx * j + nxy * k; };
  // The front's box and the lumen's value.
  std::array<int, 6> box{ dims[0], dims[1], dims[2], -1, -1, -1 };
  std::vector<double> inside;
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        if (m[at(i, j, k)])
        {
          box = { std::min(box[0], i), std::min(box[1], j), std::min(box[2], k),
            std::max(box[3], i), std::max(box[4], j), std::max(box[5], k) };
          inside.push_back(values->GetComponent(at(i, j, k), 0));
        }
      }
    }
  }
  if (inside.empty())
  {
    return change;
  }
  std::nth_element(inside.begin(), inside.begin() + inside.size() / 2, inside.end());
  const double lumen = inside[inside.size() / 2];
  change.LumenValue = lumen;
  progress.Report(0.2);
  // Each pass decides from the front the last one left, so the front moves at most one voxel
  // per pass; it stops early where nothing changes.
  for (int pass = 0; pass < passes; ++pass)
  {
    progress.Report(0.2 + 0.8 * pass / passes);
    const auto changes = HalfWayPass(values, m, dims, box, lumen, minimumContrast);
    if (changes.empty())
    {
      break;
    }
    for (const auto& [v, in] : changes)
    {
      m[v] = in;
      if (phi)
      {
        phi[v] = in ? -0.5f : 0.5f;
      }
      ++(in ? change.Added : change.Removed);
      box = { std::min(box[0], static_cast<int>(v % nx)),
        std::min(box[1], static_cast<int>((v / nx) % dims[1])),
        std::min(box[2], static_cast<int>(v / nxy)), std::max(box[3], static_cast<int>(v % nx)),
        std::max(box[4], static_cast<int>((v / nx) % dims[1])),
        std::max(box[5], static_cast<int>(v / nxy)) };
    }
  }
  mask->Modified();
  if (levelSet)
  {
    levelSet->Modified();
  }
  progress.Report(1.0);
  return change;
}

} // namespace detail
} // namespace segmentation
} // namespace lumen
