// Segmentation against its peer in the same run: Lumen's Segment() (speed image and evolution in
// a growing box around the seeds) vs plain itk::GeodesicActiveContourLevelSetImageFilter on the
// whole volume, with the same speed function, seeds (bubbles) and parameters, on the medium
// phantom and on the chest CT (one seed in the trachea). Counters: Dice of each result against
// the other (and against the phantom's truth), inside voxels.
#include "lumenITKVTKBridge.h"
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
};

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

/// The peer: the same speed function over the whole volume, the same bubbles, one GAC run.
vtkSmartPointer<vtkImageData> PlainGAC(vtkImageData* volume, const SegmentationParameters& p)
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
  gac->Update();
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
}

void RunLumen(benchmark::State& state, Case* c)
{
  if (!c)
  {
    state.SkipWithError("real data not found under the shared data folder");
    return;
  }
  for (auto _ : state)
  {
    c->LumenMask = Segment(c->Volume, c->Parameters).Mask;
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
    c->PlainMask = PlainGAC(c->Volume, c->Parameters);
  }
  Agreement(state, *c);
}

void BM_Medium_Lumen(benchmark::State& state)
{
  RunLumen(state, &MediumPhantom());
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

BENCHMARK(BM_Medium_Lumen)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_Medium_PlainGAC)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_ChestCT_Lumen)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK(BM_ChestCT_PlainGAC)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3);
BENCHMARK_MAIN();
