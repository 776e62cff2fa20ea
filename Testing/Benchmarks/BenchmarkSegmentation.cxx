// Segmentation against its peer in the same run: Lumen's Segment() (speed image and evolution in
// a growing box around the seeds, from a front flooded through the lumen to the wall) vs plain
// itk::GeodesicActiveContourLevelSetImageFilter on the whole volume from the seeds' bubbles, with
// the same speed function, seeds, weights, iteration limit and stopping rule (the front has
// stopped moving, lumenLevelSetConvergence.h), on the medium phantom and on the chest CT (one
// seed in the trachea). The limit is high enough for the plain filter to get there. Counters:
// Dice of each result against the other (and against the phantom's truth), iterations.
// The plain runs take minutes, so they are repeated once.
#include "lumenITKVTKBridge.h"
#include "lumenLevelSetConvergence.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <itkGeodesicActiveContourLevelSetImageFilter.h>
#include <itkImageRegionIteratorWithIndex.h>

#include <vtkImageData.h>
#include <vtkPointData.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>

namespace
{
using namespace lumen::segmentation;
using FloatImage = itk::Image<float, 3>;

struct Case
{
  vtkSmartPointer<vtkImageData> Volume;
  vtkSmartPointer<vtkImageData> Truth;
  SegmentationParameters Parameters;
  vtkSmartPointer<vtkImageData> LumenMask;
  vtkSmartPointer<vtkImageData> PlainMask;
  int LumenIterations = 0;
  int PlainIterations = 0;
  SegmentationStatistics LumenStatistics;
};

/// Enough for the plain filter's front to run from the bubbles along the phantom's whole tract
/// (about 2,100 iterations). The chest CT keeps the default limit (800): both fronts creep on
/// into ever smaller bronchi, and the airway test holds that limit.
constexpr int IterationLimit = 6000;

std::filesystem::path SharedData()
{
  const char* env = std::getenv("LUMEN_SHARED_DATA");
  return env ? std::filesystem::path(env) : std::filesystem::path(LUMEN_SHARED_DATA_DIR);
}

Case& MediumPhantom()
{
  static Case c = []
  {
    Case m;
    lumen::phantom::PhantomParameters p;
    p.Size = "medium";
    const auto ph = lumen::phantom::Generate(p);
    m.Volume = ph.Volume;
    m.Truth = ph.Mask;
    m.Parameters.Seeds = SegmentationParameters::SeedsFromJson(ph.Seeds, "seeds");
    m.Parameters.Iterations = IterationLimit;
    return m;
  }();
  return c;
}

Case* ChestCT()
{
  static std::unique_ptr<Case> c = []() -> std::unique_ptr<Case>
  {
    const auto folder = SharedData() / "chest-ct-dicom";
    if (!std::filesystem::exists(folder))
    {
      return nullptr;
    }
    auto m = std::make_unique<Case>();
    m->Volume = lumen::io::ReadVolume(folder);
    // A seed in the trachea, 15 mm above the carina's level.
    m->Parameters.Seeds = { Seed{ { -13.67, 70.4, 35.5 }, 4.0 } };
    return m;
  }();
  return c.get();
}

/// The peer: the same speed function over the whole volume, the same bubbles, one GAC run with
/// the same number of sparse-field layers and stopping rule as Lumen's.
vtkSmartPointer<vtkImageData> PlainGAC(
  vtkImageData* volume, const SegmentationParameters& p, int& iterations)
{
  auto speedVTK = ComputeSpeedImage(volume, p);
  FloatImage::Pointer speed = lumen::io::VTKToITK<float>(speedVTK);
  auto initial = FloatImage::New();
  initial->CopyInformation(speed);
  initial->SetRegions(speed->GetBufferedRegion());
  initial->Allocate();
  itk::ImageRegionIteratorWithIndex<FloatImage> it(initial, initial->GetBufferedRegion());
  FloatImage::PointType x;
  for (; !it.IsAtEnd(); ++it)
  {
    initial->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    double best = std::numeric_limits<double>::infinity();
    for (const Seed& s : p.Seeds)
    {
      best = std::min(best,
        std::sqrt(std::pow(x[0] - s.Point[0], 2) + std::pow(x[1] - s.Point[1], 2) +
          std::pow(x[2] - s.Point[2], 2)) -
          s.Radius);
    }
    it.Set(static_cast<float>(best));
  }
  using GAC = itk::GeodesicActiveContourLevelSetImageFilter<FloatImage, FloatImage, float>;
  auto gac = GAC::New();
  gac->SetInput(initial);
  gac->SetFeatureImage(speed);
  gac->SetPropagationScaling(p.Propagation);
  gac->SetCurvatureScaling(p.Curvature);
  gac->SetAdvectionScaling(p.Advection);
  gac->SetNumberOfIterations(static_cast<unsigned int>(p.Iterations));
  gac->SetMaximumRMSError(p.RmsThreshold);
  gac->SetNumberOfLayers(2);
  gac->SetUseImageSpacing(true);
  {
    lumen::segmentation::detail::FrontConvergence<GAC> convergence(gac, p.VolumeTolerance);
    gac->Update();
  }
  iterations = static_cast<int>(gac->GetElapsedIterations());
  FloatImage::Pointer phi = gac->GetOutput();
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->CopyStructure(speedVTK);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  const float* v = phi->GetBufferPointer();
  for (size_t i = 0, n = phi->GetBufferedRegion().GetNumberOfPixels(); i < n; ++i)
  {
    m[i] = v[i] <= 0.0f ? 1 : 0;
  }
  return mask;
}

void Agreement(benchmark::State& state, Case& c)
{
  if (c.LumenMask && c.PlainMask)
  {
    state.counters["dice_lumen_vs_plain"] = CompareMasks(c.LumenMask, c.PlainMask).Dice;
  }
  if (c.Truth && c.LumenMask)
  {
    state.counters["dice_lumen_vs_truth"] = CompareMasks(c.LumenMask, c.Truth).Dice;
  }
  if (c.Truth && c.PlainMask)
  {
    state.counters["dice_plain_vs_truth"] = CompareMasks(c.PlainMask, c.Truth).Dice;
  }
  if (c.LumenMask)
  {
    state.counters["lumen_iterations"] = c.LumenIterations;
  }
  if (c.PlainMask)
  {
    state.counters["plain_iterations"] = c.PlainIterations;
  }
}

void RunLumen(benchmark::State& state, Case* c)
{
  if (!c)
  {
    state.SkipWithError("real data not found under the shared data folder");
    return;
  }
  double processSeconds = 0.0;
  for (auto _ : state)
  {
    const std::clock_t before = std::clock();
    const SegmentationResult r = Segment(c->Volume, c->Parameters);
    processSeconds += static_cast<double>(std::clock() - before) / CLOCKS_PER_SEC;
    c->LumenMask = r.Mask;
    c->LumenIterations = r.Statistics.Iterations;
    c->LumenStatistics = r.Statistics;
  }
  // The time per phase of the last run (wall seconds): speed images, initial front and evolution,
  // and the rest (cropping, checks, pasting into the full grid); phase_* the finer phases of
  // SegmentationStatistics::PhaseSeconds; roi_voxels the final working box's size.
  // CPU time of all threads (the CPU column is the main thread's alone, which waits for ITK's
  // filter threads).
  state.counters["process_cpu_seconds"] = processSeconds / static_cast<double>(state.iterations());
  const SegmentationStatistics& s = c->LumenStatistics;
  state.counters["seconds_speed"] = s.SecondsSpeed;
  state.counters["seconds_evolution"] = s.SecondsEvolution;
  state.counters["seconds_other"] = s.SecondsTotal - s.SecondsSpeed - s.SecondsEvolution;
  state.counters["roi_growths"] = s.RoiGrowths;
  state.counters["roi_voxels"] = static_cast<double>(s.Roi[3] - s.Roi[0] + 1) *
    (s.Roi[4] - s.Roi[1] + 1) * (s.Roi[5] - s.Roi[2] + 1);
  for (const auto& [phase, seconds] : s.PhaseSeconds)
  {
    state.counters["phase_" + phase] = seconds;
  }
  Agreement(state, *c);
}

void RunPlain(benchmark::State& state, Case* c)
{
  if (!c)
  {
    state.SkipWithError("real data not found under the shared data folder");
    return;
  }
  for (auto _ : state)
  {
    c->PlainMask = PlainGAC(c->Volume, c->Parameters, c->PlainIterations);
  }
  Agreement(state, *c);
}

void BM_Medium_Lumen(benchmark::State& state)
{
  RunLumen(state, &MediumPhantom());
}
/// The same phantom with the optional resampling (resample_mm 1.5): the front evolves on a
/// 1.5 mm isotropic grid and the result comes back onto the input's 0.9 x 0.9 x 2.0 mm grid.
void BM_Medium_LumenResampled(benchmark::State& state)
{
  const Case& m = MediumPhantom();
  SegmentationParameters p = m.Parameters;
  p.ResampleMm = 1.5;
  vtkSmartPointer<vtkImageData> mask;
  for (auto _ : state)
  {
    mask = Segment(m.Volume, p).Mask;
  }
  state.counters["dice_lumen_vs_truth"] = CompareMasks(mask, m.Truth).Dice;
}
void BM_Medium_PlainGAC(benchmark::State& state)
{
  RunPlain(state, &MediumPhantom());
}
void BM_ChestCT_Lumen(benchmark::State& state)
{
  RunLumen(state, ChestCT());
}
void BM_ChestCT_PlainGAC(benchmark::State& state)
{
  RunPlain(state, ChestCT());
}
} // namespace

// Lumen's cases follow --benchmark_repetitions; the plain ones run once (minutes each).
BENCHMARK(BM_Medium_Lumen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Medium_LumenResampled)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Medium_PlainGAC)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(1);
BENCHMARK(BM_ChestCT_Lumen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_ChestCT_PlainGAC)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(1);
BENCHMARK_MAIN();
