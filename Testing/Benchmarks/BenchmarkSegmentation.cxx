// Segmentation against its peers in the same run, on the small phantom (in `lumen bench --quick`),
// the medium one and the chest CT (one seed in the trachea):
// - Lumen's Segment() (speed image and evolution in a growing box around the seeds, from a front
//   flooded through the lumen to the wall) against plain
//   itk::GeodesicActiveContourLevelSetImageFilter on the whole volume started from the same flooded
//   front: the peer computes the whole volume's speed image, floods it and builds the initial front
//   with Lumen's own functions (lumenSegmentationInternal.h, as Segment() does in its box) and
//   evolves it with the same weights, iteration limit and stopping rule. Both results must agree
//   (Dice >= 0.999): they start from the same front and differ only in the box the front moves in.
// - The evolution alone on identical inputs (the whole volume's speed image and flooded front):
//   Lumen's Evolve() against the plain filter. Same front, same speed image: the iterations must
//   be equal and the masks agree (Dice >= 0.999). Lumen's evolution is the same ITK filter (with
//   the speed image read in place rather than copied) plus what the plain one does not do: the
//   leak watch (lumenLevelSetLeak.h keeps the front of every check to restore the last one
//   before a leak), progress and cancel checkpoints and the level set copied back to VTK, so on
//   the same inputs it is no faster (0.8x to 1.1x the plain filter's speed in two runs on the
//   small phantom at a load average of 12); its gain is the box and the flooded front.
// - The gain of Lumen's initialisation: Lumen whole against the plain filter from the seeds'
//   bubbles, whose front has to cross the whole tract (minutes on the medium phantom, so run
//   once there). The two fronts reach the wall along different paths and the stop rule halts each
//   on its own, so they are required to agree less closely (Dice >= 0.99; 0.9996 measured on the
//   small phantom, 0.9999 on the medium one).
// A failed check is a benchmark error and the program exits with 1 (lumenBenchmarkCheck.h).
// Counters: Dice between the results and against the phantom's truth, iterations, phase times.
#include "lumenBenchmarkCheck.h"
#include "lumenITKVTKBridge.h"
#include "lumenLevelSetConvergence.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenSegmentationInternal.h"
#include "lumenVolumeIO.h"

#include <itkGeodesicActiveContourLevelSetImageFilter.h>
#include <itkImageRegionIteratorWithIndex.h>

#include <vtkImageData.h>
#include <vtkPointData.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>

namespace
{
using namespace lumen::segmentation;
using FloatImage = itk::Image<float, 3>;
using GAC = itk::GeodesicActiveContourLevelSetImageFilter<FloatImage, FloatImage, float>;

/// The agreement required where two results should be the same front.
constexpr double SameFrontDice = 0.999;

/// The whole volume's speed image and, on it, the front Lumen floods (the peers' inputs).
struct WholeVolumeFront
{
  vtkSmartPointer<vtkImageData> Speed;
  vtkSmartPointer<vtkImageData> Front; ///< -0.5 inside, +0.5 outside, on the whole grid
  bool Flooded = false;                ///< false: the flood was empty or reached the border
  double SecondsSpeed = 0.0;
  double SecondsFront = 0.0;
};

struct Result
{
  vtkSmartPointer<vtkImageData> Mask;
  int Iterations = 0;
};

struct Case
{
  vtkSmartPointer<vtkImageData> Volume;
  vtkSmartPointer<vtkImageData> Truth;
  SegmentationParameters Parameters;
  Result Lumen;            ///< Segment()
  Result FromFront;        ///< plain GAC from the flooded front
  Result FromBubbles;      ///< plain GAC from the seeds' bubbles
  Result EvolveLumen;      ///< Lumen's Evolve() on the whole volume's inputs
  Result EvolvePlain;      ///< plain GAC on the same inputs
  WholeVolumeFront Inputs; ///< made once, for the evolution-alone pair
  SegmentationStatistics LumenStatistics;
};

/// Enough for the plain filter's front to run from the bubbles along the phantom's whole tract
/// (about 2,100 iterations on the medium one). The chest CT keeps the default limit (800): both
/// fronts creep on into ever smaller bronchi, and the airway test holds that limit.
constexpr int IterationLimit = 6000;

std::filesystem::path SharedData()
{
  const char* env = std::getenv("LUMEN_SHARED_DATA");
  return env ? std::filesystem::path(env) : std::filesystem::path(LUMEN_SHARED_DATA_DIR);
}

Case MakePhantomCase(const char* size)
{
  Case m;
  lumen::phantom::PhantomParameters p;
  p.Size = size;
  const auto ph = lumen::phantom::Generate(p);
  m.Volume = ph.Volume;
  m.Truth = ph.Mask;
  m.Parameters.Seeds = SegmentationParameters::SeedsFromJson(ph.Seeds, "seeds");
  m.Parameters.Iterations = IterationLimit;
  return m;
}

Case* SmallPhantom()
{
  static Case c = MakePhantomCase("small");
  return &c;
}

Case* MediumPhantom()
{
  static Case c = MakePhantomCase("medium");
  return &c;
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

double SecondsSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The whole volume's speed image and the front Segment() builds in its box, built the same way
/// (FloodLumen, then InitialLevelSet) on the whole grid. A flood that is empty or reaches the
/// volume's border is not used (Segment() then starts from the bubbles too).
WholeVolumeFront FloodedFront(vtkImageData* volume, const SegmentationParameters& p)
{
  WholeVolumeFront w;
  auto t0 = std::chrono::steady_clock::now();
  w.Speed = ComputeSpeedImage(volume, p);
  w.SecondsSpeed = SecondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  int dims[3];
  w.Speed->GetDimensions(dims);
  const std::array<int, 6> whole{ 0, 0, 0, dims[0] - 1, dims[1] - 1, dims[2] - 1 };
  const lumen::segmentation::detail::Flood flood =
    lumen::segmentation::detail::FloodLumen(w.Speed, whole, p.Seeds);
  w.Flooded = lumen::segmentation::detail::FloodsInitialFront(p) && !flood.Labels.empty();
  for (int a = 0; a < 3 && w.Flooded; ++a)
  {
    w.Flooded = flood.Extent[a] > 0 && flood.Extent[a + 3] < whole[a + 3];
  }
  w.Front = lumen::segmentation::detail::InitialLevelSet(
    w.Speed, { 0, 0, 0 }, p.Seeds, w.Flooded ? &flood : nullptr);
  w.SecondsFront = SecondsSince(t0);
  return w;
}

/// The seeds' bubbles as a signed distance (mm, negative inside) on the whole grid.
FloatImage::Pointer BubbleFront(const FloatImage* speed, const std::vector<Seed>& seeds)
{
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
    for (const Seed& s : seeds)
    {
      best = std::min(best,
        std::sqrt(std::pow(x[0] - s.Point[0], 2) + std::pow(x[1] - s.Point[1], 2) +
          std::pow(x[2] - s.Point[2], 2)) -
          s.Radius);
    }
    it.Set(static_cast<float>(best));
  }
  return initial;
}

/// The peer's evolution: one plain GAC run over the whole grid with Lumen's weights, iteration
/// limit, number of sparse-field layers and stopping rule (lumenLevelSetConvergence.h).
Result PlainEvolution(const FloatImage* initial, const FloatImage* speed,
  const SegmentationParameters& p, vtkImageData* grid)
{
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
  Result r;
  r.Iterations = static_cast<int>(gac->GetElapsedIterations());
  FloatImage::Pointer phi = gac->GetOutput();
  r.Mask = vtkSmartPointer<vtkImageData>::New();
  r.Mask->CopyStructure(grid);
  r.Mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* m = static_cast<unsigned char*>(r.Mask->GetScalarPointer());
  const float* v = phi->GetBufferPointer();
  for (size_t i = 0, n = phi->GetBufferedRegion().GetNumberOfPixels(); i < n; ++i)
  {
    m[i] = v[i] <= 0.0f ? 1 : 0;
  }
  return r;
}

/// The mask of a level set (inside: <= 0).
vtkSmartPointer<vtkImageData> MaskOf(vtkImageData* levelSet)
{
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->CopyStructure(levelSet);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  const auto* v = static_cast<const float*>(levelSet->GetScalarPointer());
  for (vtkIdType i = 0, n = levelSet->GetNumberOfPoints(); i < n; ++i)
  {
    m[i] = v[i] <= 0.0f ? 1 : 0;
  }
  return mask;
}

double Dice(vtkImageData* a, vtkImageData* b)
{
  return CompareMasks(a, b).Dice;
}

/// Dice of `peer` against Lumen's result and, with a truth, of both against it.
void Agreement(benchmark::State& state, const Case& c, const Result& peer)
{
  state.counters["lumen_iterations"] = c.Lumen.Iterations;
  state.counters["plain_iterations"] = peer.Iterations;
  if (c.Truth)
  {
    state.counters["dice_lumen_vs_truth"] = Dice(c.Lumen.Mask, c.Truth);
    state.counters["dice_plain_vs_truth"] = Dice(peer.Mask, c.Truth);
  }
}

/// Segment() once, outside the timing, when a peer runs before Lumen's own benchmark did.
void EnsureLumen(Case& c)
{
  if (!c.Lumen.Mask)
  {
    const SegmentationResult r = Segment(c.Volume, c.Parameters);
    c.Lumen = { r.Mask, r.Statistics.Iterations };
    c.LumenStatistics = r.Statistics;
  }
}

bool Available(benchmark::State& state, Case* c)
{
  return lumen::bench::Require(
    state, c != nullptr, "real data not found under the shared data folder (LUMEN_SHARED_DATA)");
}

void RunLumen(benchmark::State& state, Case* c)
{
  if (!Available(state, c))
  {
    return;
  }
  double processSeconds = 0.0;
  for (auto _ : state)
  {
    const std::clock_t before = std::clock();
    const SegmentationResult r = Segment(c->Volume, c->Parameters);
    processSeconds += static_cast<double>(std::clock() - before) / CLOCKS_PER_SEC;
    c->Lumen = { r.Mask, r.Statistics.Iterations };
    c->LumenStatistics = r.Statistics;
  }
  // CPU time of all threads (the CPU column is the main thread's alone, which waits for ITK's
  // filter threads); the wall time per phase of the last run (SegmentationStatistics); the final
  // working box's size.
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
  if (c->Truth)
  {
    state.counters["dice_lumen_vs_truth"] = Dice(c->Lumen.Mask, c->Truth);
  }
}

/// The peer on equal terms: the whole volume's speed image, Lumen's flooded front on it, the
/// plain filter. Timed whole (speed, front and evolution); the phases are counters.
void RunPlainFromFront(benchmark::State& state, Case* c)
{
  if (!Available(state, c))
  {
    return;
  }
  WholeVolumeFront w;
  double secondsEvolution = 0.0;
  for (auto _ : state)
  {
    w = FloodedFront(c->Volume, c->Parameters);
    const auto t0 = std::chrono::steady_clock::now();
    FloatImage::Pointer speed = lumen::io::VTKToITK<float>(w.Speed);
    FloatImage::Pointer front = lumen::io::VTKToITK<float>(w.Front);
    c->FromFront = PlainEvolution(front, speed, c->Parameters, w.Speed);
    secondsEvolution = SecondsSince(t0);
  }
  state.counters["seconds_speed"] = w.SecondsSpeed;
  state.counters["seconds_front"] = w.SecondsFront;
  state.counters["seconds_evolution"] = secondsEvolution;
  if (!lumen::bench::Require(state, w.Flooded,
        "the whole volume's flood is empty or reaches its border: Segment() would not start "
        "from a flooded front either, so this peer is not the same front"))
  {
    return;
  }
  EnsureLumen(*c);
  const double dice = Dice(c->Lumen.Mask, c->FromFront.Mask);
  state.counters["dice_lumen_vs_plain"] = dice;
  Agreement(state, *c, c->FromFront);
  lumen::bench::Require(state, dice >= SameFrontDice,
    "Lumen's result and the plain filter's from the same flooded front differ: Dice " +
      std::to_string(dice) + " < " + std::to_string(SameFrontDice));
}

/// The evolution alone, on identical inputs made once: the whole volume's speed image and the
/// flooded front on it (as ITK images for the plain filter, converted outside the timing).
struct EvolutionInputs
{
  WholeVolumeFront Whole;
  FloatImage::Pointer Speed;
  FloatImage::Pointer Front;
};

const EvolutionInputs& InputsOf(Case& c)
{
  static std::map<const Case*, EvolutionInputs> cache;
  auto found = cache.find(&c);
  if (found == cache.end())
  {
    EvolutionInputs in;
    in.Whole = FloodedFront(c.Volume, c.Parameters);
    in.Speed = lumen::io::VTKToITK<float>(in.Whole.Speed);
    in.Front = lumen::io::VTKToITK<float>(in.Whole.Front);
    found = cache.emplace(&c, std::move(in)).first;
  }
  return found->second;
}

void RunEvolveLumen(benchmark::State& state, Case* c)
{
  if (!Available(state, c))
  {
    return;
  }
  const EvolutionInputs& in = InputsOf(*c);
  for (auto _ : state)
  {
    const lumen::segmentation::detail::EvolutionOutput out = lumen::segmentation::detail::Evolve(
      in.Whole.Speed, in.Whole.Front, c->Parameters, lumen::Progress(), RunOptions());
    c->EvolveLumen = { MaskOf(out.LevelSet), out.Iterations };
  }
  state.counters["level_set_iterations"] = c->EvolveLumen.Iterations;
}

/// The plain filter on the same inputs as RunEvolveLumen: the same front, speed image and stop
/// rule, so the same number of iterations and the same mask (Dice >= 0.999).
void RunEvolvePlain(benchmark::State& state, Case* c)
{
  if (!Available(state, c))
  {
    return;
  }
  const EvolutionInputs& in = InputsOf(*c);
  for (auto _ : state)
  {
    c->EvolvePlain = PlainEvolution(in.Front, in.Speed, c->Parameters, in.Whole.Speed);
  }
  state.counters["level_set_iterations"] = c->EvolvePlain.Iterations;
  if (!c->EvolveLumen.Mask)
  {
    const lumen::segmentation::detail::EvolutionOutput out = lumen::segmentation::detail::Evolve(
      in.Whole.Speed, in.Whole.Front, c->Parameters, lumen::Progress(), RunOptions());
    c->EvolveLumen = { MaskOf(out.LevelSet), out.Iterations };
  }
  const double dice = Dice(c->EvolveLumen.Mask, c->EvolvePlain.Mask);
  state.counters["dice_lumen_vs_plain"] = dice;
  lumen::bench::RequireEqualCounts(state, c->EvolveLumen.Iterations, c->EvolvePlain.Iterations,
    "iterations of Lumen's evolution and the plain filter's on the same inputs");
  lumen::bench::Require(state, dice >= SameFrontDice,
    "Lumen's evolution and the plain filter's on the same inputs differ: Dice " +
      std::to_string(dice) + " < " + std::to_string(SameFrontDice));
}

/// The gain of Lumen's initialisation: the plain filter over the whole volume from the seeds'
/// bubbles (the speed image and the bubbles timed with it). Both fronts stop where the front no
/// longer moves, reached along different paths, so they agree less closely than from one front.
constexpr double BubblesDice = 0.99;

void RunPlainFromBubbles(benchmark::State& state, Case* c)
{
  if (!Available(state, c))
  {
    return;
  }
  for (auto _ : state)
  {
    auto speedVTK = ComputeSpeedImage(c->Volume, c->Parameters);
    FloatImage::Pointer speed = lumen::io::VTKToITK<float>(speedVTK);
    FloatImage::Pointer initial = BubbleFront(speed, c->Parameters.Seeds);
    c->FromBubbles = PlainEvolution(initial, speed, c->Parameters, speedVTK);
  }
  EnsureLumen(*c);
  const double dice = Dice(c->Lumen.Mask, c->FromBubbles.Mask);
  state.counters["dice_lumen_vs_plain"] = dice;
  Agreement(state, *c, c->FromBubbles);
  lumen::bench::Require(state, dice >= BubblesDice,
    "Lumen's result and the plain filter's from the bubbles differ: Dice " + std::to_string(dice) +
      " < " + std::to_string(BubblesDice));
}

void BM_Small_Lumen(benchmark::State& state)
{
  RunLumen(state, SmallPhantom());
}
void BM_Small_PlainGACFromFront(benchmark::State& state)
{
  RunPlainFromFront(state, SmallPhantom());
}
void BM_Small_EvolveLumen(benchmark::State& state)
{
  RunEvolveLumen(state, SmallPhantom());
}
void BM_Small_EvolvePlainGAC(benchmark::State& state)
{
  RunEvolvePlain(state, SmallPhantom());
}
void BM_Small_PlainGAC(benchmark::State& state)
{
  RunPlainFromBubbles(state, SmallPhantom());
}
void BM_Medium_Lumen(benchmark::State& state)
{
  RunLumen(state, MediumPhantom());
}
/// The same phantom with the optional resampling (resample_mm 1.5): the front evolves on a
/// 1.5 mm isotropic grid and the result comes back onto the input's 0.9 x 0.9 x 2.0 mm grid.
void BM_Medium_LumenResampled(benchmark::State& state)
{
  const Case& m = *MediumPhantom();
  SegmentationParameters p = m.Parameters;
  p.ResampleMm = 1.5;
  vtkSmartPointer<vtkImageData> mask;
  for (auto _ : state)
  {
    mask = Segment(m.Volume, p).Mask;
  }
  state.counters["dice_lumen_vs_truth"] = Dice(mask, m.Truth);
}
void BM_Medium_PlainGACFromFront(benchmark::State& state)
{
  RunPlainFromFront(state, MediumPhantom());
}
void BM_Medium_EvolveLumen(benchmark::State& state)
{
  RunEvolveLumen(state, MediumPhantom());
}
void BM_Medium_EvolvePlainGAC(benchmark::State& state)
{
  RunEvolvePlain(state, MediumPhantom());
}
void BM_Medium_PlainGAC(benchmark::State& state)
{
  RunPlainFromBubbles(state, MediumPhantom());
}
void BM_ChestCT_Lumen(benchmark::State& state)
{
  RunLumen(state, ChestCT());
}
void BM_ChestCT_PlainGACFromFront(benchmark::State& state)
{
  RunPlainFromFront(state, ChestCT());
}
void BM_ChestCT_PlainGAC(benchmark::State& state)
{
  RunPlainFromBubbles(state, ChestCT());
}
} // namespace

// Each follows --benchmark_repetitions but the plain runs from the medium phantom's and the chest
// CT's bubbles, which take minutes and run once.
BENCHMARK(BM_Small_Lumen)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Small_PlainGACFromFront)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Small_EvolveLumen)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Small_EvolvePlainGAC)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Small_PlainGAC)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Medium_Lumen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Medium_LumenResampled)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Medium_PlainGACFromFront)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Medium_EvolveLumen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Medium_EvolvePlainGAC)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Medium_PlainGAC)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(1);
BENCHMARK(BM_ChestCT_Lumen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_ChestCT_PlainGACFromFront)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_ChestCT_PlainGAC)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(1);
LUMEN_BENCHMARK_MAIN();
