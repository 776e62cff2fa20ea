// Phantom generation: the small and medium phantoms, and, as the peer, the naive mask that tests
// every voxel against the whole centreline (what the slice rasteriser's culling avoids).
#include "lumenPhantom.h"
#include "lumenPhantomAnatomy.h"

#include <benchmark/benchmark.h>

#include <vector>

namespace
{

void Generate(benchmark::State& state, const char* size)
{
  lumen::phantom::PhantomParameters parameters;
  parameters.Size = size;
  for (auto _ : state)
  {
    const auto phantom = lumen::phantom::Generate(parameters);
    benchmark::DoNotOptimize(phantom.Volume->GetScalarPointer());
  }
  const auto grid = lumen::phantom::GetGrid(parameters);
  state.counters["voxels"] = static_cast<double>(grid.NumberOfVoxels());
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
void BM_NaiveMaskSmall(benchmark::State& state)
{
  const auto& anatomy = lumen::phantom::Anatomy::Get();
  const auto grid = lumen::phantom::GetGrid(lumen::phantom::PhantomParameters());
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
}

} // namespace

BENCHMARK(BM_PhantomSmall)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PhantomMedium)->Unit(benchmark::kMillisecond)->MinTime(5.0);
BENCHMARK(BM_NaiveMaskSmall)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
