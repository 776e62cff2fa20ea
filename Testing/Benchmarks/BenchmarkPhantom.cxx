// Phantom generation: the small and medium phantoms on one thread and on all cores, and, as the
// peer, the naive mask that tests every voxel against the whole centreline on one thread (what
// the slice rasteriser's culling avoids; the peer makes the mask only, Lumen the volume as well).
// Checks (a mismatch is a benchmark error and the program exits with 1): the phantom's mask
// equals the naive mask voxel for voxel, and the bytes of the volume and the mask made on all
// cores equal those made on one thread.
#include "lumenBenchmarkCheck.h"
#include "lumenPhantom.h"
#include "lumenPhantomAnatomy.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace
{
using lumen::phantom::Phantom;
using lumen::phantom::PhantomParameters;

PhantomParameters Parameters(const std::string& size)
{
  PhantomParameters p;
  p.Size = size;
  return p;
}

/// The phantom of that size made on one thread, once: the answer the others are checked against.
const Phantom& OneThread(const std::string& size)
{
  static std::map<std::string, Phantom> cache;
  auto found = cache.find(size);
  if (found == cache.end())
  {
    found = cache.emplace(size, lumen::phantom::Generate(Parameters(size), {}, 1)).first;
  }
  return found->second;
}

bool SameBytes(vtkImageData* a, vtkImageData* b)
{
  vtkDataArray* x = a->GetPointData()->GetScalars();
  vtkDataArray* y = b->GetPointData()->GetScalars();
  const auto bytes = x->GetDataSize() * x->GetDataTypeSize();
  return x->GetDataType() == y->GetDataType() && x->GetDataSize() == y->GetDataSize() &&
    std::memcmp(x->GetVoidPointer(0), y->GetVoidPointer(0), static_cast<size_t>(bytes)) == 0;
}

/// state.range(0): threads (0: all cores).
void Generate(benchmark::State& state, const std::string& size)
{
  const auto threads = static_cast<unsigned int>(state.range(0));
  const PhantomParameters parameters = Parameters(size);
  Phantom phantom;
  for (auto _ : state)
  {
    phantom = lumen::phantom::Generate(parameters, {}, threads);
    benchmark::DoNotOptimize(phantom.Volume->GetScalarPointer());
  }
  const auto grid = lumen::phantom::GetGrid(parameters);
  state.counters["voxels"] = static_cast<double>(grid.NumberOfVoxels());
  const Phantom& reference = OneThread(size);
  lumen::bench::Require(state,
    SameBytes(phantom.Volume, reference.Volume) && SameBytes(phantom.Mask, reference.Mask),
    "the " + size + " phantom on " + std::to_string(threads) +
      " threads (0: all cores) differs from the one made on one thread");
}

void BM_PhantomSmall(benchmark::State& state)
{
  Generate(state, "small");
}

void BM_PhantomMedium(benchmark::State& state)
{
  Generate(state, "medium");
}

/// The peer: every voxel of the small grid against every centreline piece, mask only, one thread.
/// Its mask must equal the phantom's voxel for voxel.
void BM_NaiveMaskSmall(benchmark::State& state)
{
  const auto& anatomy = lumen::phantom::Anatomy::Get();
  const auto grid = lumen::phantom::GetGrid(Parameters("small"));
  const Eigen::Vector3d centre(lumen::phantom::FieldOfViewCentre[0],
    lumen::phantom::FieldOfViewCentre[1], lumen::phantom::FieldOfViewCentre[2]);
  std::vector<unsigned char> mask(static_cast<size_t>(grid.NumberOfVoxels()));
  for (auto _ : state)
  {
    size_t n = 0;
    for (int k = 0; k < grid.Size[2]; ++k)
    {
      for (int j = 0; j < grid.Size[1]; ++j)
      {
        for (int i = 0; i < grid.Size[0]; ++i)
        {
          const Eigen::Vector3d x = grid.IndexToPhysical(Eigen::Vector3d(i, j, k)) - centre;
          mask[n++] = anatomy.Evaluate(x).Distance < 0.0;
        }
      }
    }
    benchmark::DoNotOptimize(mask.data());
  }
  state.counters["voxels"] = static_cast<double>(grid.NumberOfVoxels());
  const auto* phantomMask =
    static_cast<const unsigned char*>(OneThread("small").Mask->GetScalarPointer());
  double differing = 0.0, inside = 0.0;
  for (size_t i = 0; i < mask.size(); ++i)
  {
    differing += (mask[i] != 0) != (phantomMask[i] != 0) ? 1.0 : 0.0;
    inside += mask[i] ? 1.0 : 0.0;
  }
  state.counters["inside_voxels"] = inside;
  lumen::bench::RequireEqualCounts(
    state, differing, 0.0, "voxels where the naive mask and the small phantom's mask differ");
}

} // namespace

// One thread (against the one-thread peer), then all cores (threads:0).
BENCHMARK(BM_PhantomSmall)
  ->ArgName("threads")
  ->Arg(1)
  ->Arg(0)
  ->Unit(benchmark::kMillisecond)
  ->MinTime(0.5);
BENCHMARK(BM_PhantomMedium)
  ->ArgName("threads")
  ->Arg(1)
  ->Arg(0)
  ->Unit(benchmark::kMillisecond)
  ->MinTime(2.0);
BENCHMARK(BM_NaiveMaskSmall)->Unit(benchmark::kMillisecond)->Iterations(1);
LUMEN_BENCHMARK_MAIN();
