// What the phantoms share inside the module: a tissue value and its partial-volume blending,
// the seeded noise (a hash of the seed and the voxel, so the bytes do not depend on the thread
// count), the images, the seed points of seeds.json and the slice loop on all cores.
#ifndef lumenPhantomInternal_h
#define lumenPhantomInternal_h

#include "lumenGeometry.h"
#include "lumenJson.h"
#include "lumenPhantom.h"
#include "lumenProgress.h"

#include <Eigen/Core>
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lumen
{
namespace phantom
{
namespace detail
{

constexpr double Pi = 3.14159265358979323846;

/// A tissue's value: HU in [0] for CT, R, G, B for the cryosection colours.
struct Value
{
  float C[3];
};

/// Moves `v` towards `tissue` by `fraction` (clamped to [0, 1]).
void Blend(Value& v, const Value& tissue, double fraction);

/// Fraction of a voxel of width `width` (along the boundary normal) on the inside of a boundary
/// at signed distance `d` (negative inside).
double Inside(double d, double width);

std::uint64_t SplitMix(std::uint64_t x);
/// A standard normal deviate that depends only on the seed and the sample's number.
double Gaussian(std::uint64_t seedKey, std::uint64_t n);

vtkSmartPointer<vtkImageData> NewImage(const ImageGeometry& grid, int type, int components);

/// A point of seeds.json: name, point (mm), index (voxel), radius (mm) and arc_length (mm).
Json PointJson(const std::string& name, const Eigen::Vector3d& point, double radius, double s,
  const ImageGeometry& grid);

/// Calls a worker for every slice k in [0, slices) on `threads` threads (0: all cores, up to 16);
/// `makeWorker` is called once per thread, so each worker owns its scratch memory. Reports
/// progress to [0, 0.98] of `progress`, stops on cancel (CancelledError) and rethrows a worker's
/// exception.
void ForEachSlice(int slices, const std::function<std::function<void(int)>()>& makeWorker,
  const Progress& progress, unsigned int threads = 0);

/// Fills every slice with `rasteriser.Fill(k, distance, arc, width)`, each thread with its own
/// three scratch rows of the slice's size (see ForEachSlice).
template <typename Rasteriser>
void FillSlices(const Rasteriser& rasteriser, const ImageGeometry& grid, const Progress& progress,
  unsigned int threads)
{
  const size_t pixels = static_cast<size_t>(grid.Size[0]) * grid.Size[1];
  ForEachSlice(
    grid.Size[2],
    [&]
    {
      auto scratch = std::make_shared<std::array<std::vector<float>, 3>>();
      for (auto& v : *scratch)
      {
        v.resize(pixels);
      }
      return [&rasteriser, scratch](int k)
      { rasteriser.Fill(k, (*scratch)[0], (*scratch)[1], (*scratch)[2]); };
    },
    progress, threads);
}

/// The airway or colon phantom (lumenPhantomOrgans.cxx), its slices filled on `threads` threads.
Phantom GenerateTubePhantom(
  const PhantomParameters& parameters, const Progress& progress, unsigned int threads);

} // namespace detail
} // namespace phantom
} // namespace lumen

#endif
