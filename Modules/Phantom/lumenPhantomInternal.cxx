#include "lumenPhantomInternal.h"

#include <vtkPointData.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>
#include <vector>

namespace lumen
{
namespace phantom
{
namespace detail
{

void Blend(Value& v, const Value& tissue, double fraction)
{
  if (fraction <= 0.0)
  {
    return;
  }
  const float f = static_cast<float>(std::min(fraction, 1.0));
  for (int c = 0; c < 3; ++c)
  {
    v.C[c] += (tissue.C[c] - v.C[c]) * f;
  }
}

double Inside(double d, double width)
{
  return std::clamp(0.5 - d / width, 0.0, 1.0);
}

std::uint64_t SplitMix(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double Gaussian(std::uint64_t seedKey, std::uint64_t n)
{
  const std::uint64_t h1 = SplitMix(seedKey ^ (2 * n));
  const std::uint64_t h2 = SplitMix(seedKey ^ (2 * n + 1));
  const double u1 = (static_cast<double>(h1 >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(h2 >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * Pi * u2);
}

vtkSmartPointer<vtkImageData> NewImage(const ImageGeometry& grid, int type, int components)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(grid.Size[0], grid.Size[1], grid.Size[2]);
  image->SetSpacing(grid.Spacing.data());
  image->SetOrigin(grid.Origin.data());
  image->AllocateScalars(type, components);
  return image;
}

Json PointJson(const std::string& name, const Eigen::Vector3d& point, double radius, double s,
  const ImageGeometry& grid)
{
  const Eigen::Vector3d index = grid.PhysicalToIndex(point);
  Json j;
  j["name"] = name;
  j["point"] = { point.x(), point.y(), point.z() };
  j["index"] = { std::lround(index.x()), std::lround(index.y()), std::lround(index.z()) };
  j["radius"] = radius;
  j["arc_length"] = s;
  return j;
}

void ForEachSlice(int slices, const std::function<std::function<void(int)>()>& makeWorker,
  const Progress& progress, unsigned int threads)
{
  const Progress rasterising = progress.Sub(0.0, 0.98, "voxels");
  std::atomic<int> next{ 0 };
  std::atomic<int> done{ 0 };
  std::atomic<bool> stop{ false };
  std::exception_ptr failure;
  std::atomic<bool> failed{ false };
  const auto work = [&](bool reporter)
  {
    try
    {
      const std::function<void(int)> fill = makeWorker();
      for (int k = next++; k < slices && !stop; k = next++)
      {
        fill(k);
        ++done;
        if (reporter)
        {
          rasterising.Report(static_cast<double>(done) / slices);
        }
        else if (progress.IsCancelled())
        {
          break;
        }
      }
    }
    catch (...)
    {
      if (!failed.exchange(true))
      {
        failure = std::current_exception();
      }
      stop = true;
    }
  };
  if (threads == 0)
  {
    threads = std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
  }
  std::vector<std::thread> helpers;
  for (unsigned int t = 1; t < threads; ++t)
  {
    helpers.emplace_back(work, false);
  }
  work(true);
  for (std::thread& helper : helpers)
  {
    helper.join();
  }
  if (failure)
  {
    std::rethrow_exception(failure);
  }
  progress.CheckCancelled();
}

} // namespace detail
} // namespace phantom
} // namespace lumen
