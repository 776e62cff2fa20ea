// The level-set evolution: ITK's geodesic active contour for edge speed, and for threshold and
// cluster speed in [-1, 1] the region-competition form ITK-SNAP uses (propagation by the speed
// itself, curvature with unit weight rather than the speed, so a negative speed does not
// roughen the front). The initial front is not the seeds' bubbles alone: it is the bubbles plus
// the voxels connected to them through a clearly positive speed, grown on down the speed to its
// valley (the wall), so the evolution starts at the wall everywhere and only refines the front
// (ITK-SNAP users get the same effect by placing bubbles all along an organ). From bubbles alone
// the front needs thousands of iterations to run along a long tube, because near a wall the
// advection term keeps the time step small.
#include "lumenError.h"
#include "lumenITKProgress.h"
#include "lumenITKVTKBridge.h"
#include "lumenLevelSetConvergence.h"
#include "lumenLevelSetLeak.h"
#include "lumenSegmentationInternal.h"
#include "lumenVolumeIO.h"

#include <itkGeodesicActiveContourLevelSetFunction.h>
#include <itkGeodesicActiveContourLevelSetImageFilter.h>
#include <itkGradientRecursiveGaussianImageFilter.h>
#include <itkSegmentationLevelSetFunction.h>
#include <itkSegmentationLevelSetImageFilter.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

namespace lumen
{
namespace segmentation
{

namespace
{
using FloatImage = itk::Image<float, 3>;

/// Region competition: the speed image is the feature image as given, no advection.
class RegionCompetitionFunction : public itk::SegmentationLevelSetFunction<FloatImage, FloatImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(RegionCompetitionFunction);
  using Self = RegionCompetitionFunction;
  using Superclass = itk::SegmentationLevelSetFunction<FloatImage, FloatImage>;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(RegionCompetitionFunction, SegmentationLevelSetFunction);

  void CalculateSpeedImage() override
  {
    const FeatureImageType* feature = this->GetFeatureImage();
    ImageType* speed = this->GetSpeedImage();
    std::copy_n(feature->GetBufferPointer(), feature->GetBufferedRegion().GetNumberOfPixels(),
      speed->GetBufferPointer());
  }

protected:
  RegionCompetitionFunction() = default;
  ~RegionCompetitionFunction() override = default;
};

class RegionCompetitionFilter
  : public itk::SegmentationLevelSetImageFilter<FloatImage, FloatImage, float>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(RegionCompetitionFilter);
  using Self = RegionCompetitionFilter;
  using Superclass = itk::SegmentationLevelSetImageFilter<FloatImage, FloatImage, float>;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(RegionCompetitionFilter, SegmentationLevelSetImageFilter);

protected:
  RegionCompetitionFilter()
  {
    this->m_Function = RegionCompetitionFunction::New();
    this->SetSegmentationFunction(this->m_Function);
  }
  ~RegionCompetitionFilter() override = default;

private:
  RegionCompetitionFunction::Pointer m_Function;
};

/// ITK's geodesic active contour without its copy of the speed image: the propagation reads the
/// speed image as given. The advection field stays ITK's own (-grad g, a recursive-Gaussian
/// derivative at DerivativeSigma, interpolated where the surface lies): central differences of
/// the smoothed speed were a second faster on the medium phantom, but on the chest CT, where the
/// front is still creeping into small bronchi at the iteration limit, they drifted from the plain
/// filter's result (Dice 0.97 between them; 1.00 with ITK's field).
class EdgeFunction : public itk::GeodesicActiveContourLevelSetFunction<FloatImage, FloatImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(EdgeFunction);
  using Self = EdgeFunction;
  using Superclass = itk::GeodesicActiveContourLevelSetFunction<FloatImage, FloatImage>;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(EdgeFunction, GeodesicActiveContourLevelSetFunction);

  void AllocateSpeedImage() override
  {
    // Read-only use: the level-set function never writes its speed image.
    this->m_SpeedImage = const_cast<FloatImage*>(this->GetFeatureImage());
    this->m_Interpolator->SetInputImage(this->m_SpeedImage);
  }
  void CalculateSpeedImage() override {}
  // ITK's advection field (-grad g, a recursive-Gaussian derivative at DerivativeSigma) without
  // its second vector image: the derivative filter's output is negated in place and used as is.
  void AllocateAdvectionImage() override
  {
    if (this->GetDerivativeSigma() == 0.0)
    {
      Superclass::AllocateAdvectionImage();
    }
  }
  void CalculateAdvectionImage() override
  {
    if (this->GetDerivativeSigma() == 0.0)
    {
      Superclass::CalculateAdvectionImage();
      return;
    }
    using Derivative = itk::GradientRecursiveGaussianImageFilter<FloatImage, VectorImageType>;
    auto derivative = Derivative::New();
    derivative->SetInput(this->GetFeatureImage());
    derivative->SetSigma(this->GetDerivativeSigma());
    detail::RunITKFilter(derivative.GetPointer(), this->Reporter, this->Options, "advection field");
    typename VectorImageType::Pointer field = derivative->GetOutput();
    auto* v = field->GetBufferPointer();
    for (size_t i = 0, n = field->GetBufferedRegion().GetNumberOfPixels(); i < n; ++i)
    {
      for (unsigned int a = 0; a < 3; ++a)
      {
        v[i][a] = -v[i][a];
      }
    }
    this->SetAdvectionImage(field);
  }

  /// The progress and options of the advection field's derivative (CalculateAdvectionImage runs
  /// it through RunITKFilter, so it must be called outside the level-set filter's Update).
  void SetReporting(const Progress& progress, const RunOptions& options)
  {
    this->Reporter = progress;
    this->Options = options;
  }

protected:
  EdgeFunction() = default;
  ~EdgeFunction() override = default;

private:
  Progress Reporter;
  RunOptions Options;
};

/// A level-set filter whose setup reports progress and can be cancelled between its steps (the
/// initial front's zero crossing, the sparse field's layers, the background), within each
/// iteration and before its output's last pass: ITK's setup takes seconds on a few million voxels
/// and reports nothing before the first iteration. Each
/// checkpoint fires a progress event, whose observer (RunITKFilter) sets AbortGenerateData on a
/// cancel; the checkpoint then throws ProcessAborted as ITK's own iteration loop does.
template <class TFilter>
class ReportingSetup : public TFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ReportingSetup);
  using Self = ReportingSetup;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

protected:
  ReportingSetup() = default;
  ~ReportingSetup() override = default;

  void CopyInputToOutput() override
  {
    this->Checkpoint();
    TFilter::CopyInputToOutput();
    this->Checkpoint();
  }
  void Initialize() override
  {
    TFilter::Initialize();
    this->Checkpoint();
  }
  void InitializeBackgroundPixels() override
  {
    this->Checkpoint();
    TFilter::InitializeBackgroundPixels();
  }
  /// Between an iteration's two parts: the changes over the active layer (a third of its time),
  /// then their update of the layers (two thirds; 0.04 to 0.12 s on the medium phantom).
  void ApplyUpdate(const typename TFilter::TimeStepType& dt) override
  {
    this->Checkpoint();
    TFilter::ApplyUpdate(dt);
  }
  void PostProcessOutput() override
  {
    this->Checkpoint();
    TFilter::PostProcessOutput();
  }

private:
  /// Reports the progress as it stands (0 in the setup, the iterations' share at the end).
  void Checkpoint()
  {
    // The event alone: UpdateProgress(GetProgress()) would round the value down a little.
    this->InvokeEvent(itk::ProgressEvent());
    if (this->GetAbortGenerateData())
    {
      throw itk::ProcessAborted(__FILE__, __LINE__);
    }
  }
};

///@{
/// The growth rule of the leak watch starts once the front holds this many voxels and this many
/// times its initial voxels: before that it is the seeds' bubbles and the lumen right around
/// them, which may well double in ten iterations.
constexpr long long LeakMinimumVoxels = 2000;
constexpr long long LeakMinimumGrowth = 8;
///@}

/// The voxel loops report progress every this many voxels (a few milliseconds of work), so a
/// cancel is seen within that.
constexpr size_t ReportEvery = size_t(1) << 20;

/// The speed above which a voxel is taken into the initial front: well inside the lumen for the
/// edge speed (g = 0.5 where the gradient equals the contrast).
constexpr float InitialSpeed = 0.5f;
/// The coarse guess of the flood (PredictFloodExtent) takes voxels down to this speed (a gradient
/// 1.5 times the contrast at exponent 3), so that it rather overestimates the flood.
constexpr float PredictedSpeed = 0.2f;

/// Grows the inside of `phi` (-0.5 inside, +0.5 outside, on the grid of `s`, nx x ny x nz) from
/// its border down the speed: a face neighbour joins while its speed is positive and lower than
/// that of the voxel it is reached from. This stops at the speed's valley, which is the wall for
/// the edge speed (where the advection term pulls the front), so the front starts at the wall
/// rather than where the speed first drops below InitialSpeed.
void DescendToEdge(
  const float* s, const std::array<int, 3>& size, float* phi, const Progress& progress)
{
  const long nx = size[0], ny = size[1], nz = size[2];
  const long offsets[6] = { -1, 1, -nx, nx, -nx * ny, nx * ny };
  auto neighbour = [&](int d, long x, long y, long z)
  {
    switch (d)
    {
      case 0:
        return x > 0;
      case 1:
        return x + 1 < nx;
      case 2:
        return y > 0;
      case 3:
        return y + 1 < ny;
      case 4:
        return z > 0;
      default:
        return z + 1 < nz;
    }
  };
  std::vector<long> queue;
  for (long z = 0, i = 0; z < nz; ++z)
  {
    progress.Report(0.3 * z / nz);
    for (long y = 0; y < ny; ++y)
    {
      for (long x = 0; x < nx; ++x, ++i)
      {
        if (phi[i] > 0.0f)
        {
          continue;
        }
        for (int d = 0; d < 6; ++d)
        {
          if (neighbour(d, x, y, z) && phi[i + offsets[d]] > 0.0f)
          {
            queue.push_back(i);
            break;
          }
        }
      }
    }
  }
  for (size_t q = 0; q < queue.size(); ++q)
  {
    if (q % ReportEvery == 0)
    {
      progress.Report(0.3 + 0.4 * q / queue.size());
    }
    const long i = queue[q];
    const long x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
    for (int d = 0; d < 6; ++d)
    {
      if (!neighbour(d, x, y, z))
      {
        continue;
      }
      const long j = i + offsets[d];
      if (phi[j] > 0.0f && s[j] > 0.0f && s[j] < s[i])
      {
        phi[j] = -0.5f;
        queue.push_back(j);
      }
    }
  }
  // The grown region's border voxels are the valley itself: the wall passes through their
  // centres, so the zero level goes there too.
  std::vector<long> border;
  for (size_t q = 0; q < queue.size(); ++q)
  {
    if (q % ReportEvery == 0)
    {
      progress.Report(0.7 + 0.3 * q / queue.size());
    }
    const long i = queue[q];
    const long x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
    for (int d = 0; d < 6; ++d)
    {
      if (neighbour(d, x, y, z) && phi[i + offsets[d]] > 0.0f)
      {
        border.push_back(i);
        break;
      }
    }
  }
  for (const long i : border)
  {
    phi[i] = 0.0f;
  }
}

/// The voxels (rounded indices on `g`'s grid) of the seeds' centres.
std::vector<std::array<long, 3>> SeedVoxels(const ImageGeometry& g, const std::vector<Seed>& seeds)
{
  std::vector<std::array<long, 3>> voxels;
  for (const Seed& seed : seeds)
  {
    const Eigen::Vector3d c =
      g.PhysicalToIndex(Eigen::Vector3d(seed.Point[0], seed.Point[1], seed.Point[2]));
    voxels.push_back({ static_cast<long>(std::floor(c[0] + 0.5)),
      static_cast<long>(std::floor(c[1] + 0.5)), static_cast<long>(std::floor(c[2] + 0.5)) });
  }
  return voxels;
}

/// Face-connected fill of the voxels with s >= threshold (an n[0] x n[1] x n[2] grid) from those
/// of `starts` that qualify, into `labels` (1 filled, 0 not; left empty when no start
/// qualifies). A scanline fill: a popped voxel fills its whole run along x and pushes the first
/// voxel of every open run next to it in the four neighbouring rows. Returns the filled voxels'
/// box (i0, j0, k0, i1, j1, k1).
std::array<long, 6> ScanlineFill(const float* s, const std::array<int, 3>& n, float threshold,
  const std::vector<std::array<long, 3>>& starts, std::vector<unsigned char>& labels,
  const Progress& progress)
{
  const long nx = n[0], ny = n[1], nz = n[2];
  std::vector<std::array<long, 3>> stack;
  for (const auto& v : starts)
  {
    if (v[0] >= 0 && v[0] < nx && v[1] >= 0 && v[1] < ny && v[2] >= 0 && v[2] < nz &&
      s[v[0] + nx * (v[1] + ny * v[2])] >= threshold)
    {
      stack.push_back(v);
    }
  }
  std::array<long, 6> extent{ nx, ny, nz, -1, -1, -1 };
  labels.clear();
  if (stack.empty())
  {
    return extent;
  }
  labels.assign(static_cast<size_t>(nx) * ny * nz, 0);
  unsigned char* label = labels.data();
  auto open = [&](size_t i) { return label[i] == 0 && s[i] >= threshold; };
  // The number of voxels filled is not known before: the progress only says the fill goes on.
  size_t runs = 0;
  while (!stack.empty())
  {
    if (++runs % (size_t(1) << 16) == 0)
    {
      progress.Report(0.0);
    }
    const auto [x, y, z] = stack.back();
    stack.pop_back();
    const size_t row = static_cast<size_t>(nx) * (y + static_cast<size_t>(ny) * z);
    if (!open(row + x))
    {
      continue;
    }
    long x0 = x, x1 = x;
    while (x0 > 0 && open(row + x0 - 1))
    {
      --x0;
    }
    while (x1 + 1 < nx && open(row + x1 + 1))
    {
      ++x1;
    }
    std::fill(label + row + x0, label + row + x1 + 1, static_cast<unsigned char>(1));
    extent = { std::min(extent[0], x0), std::min(extent[1], y), std::min(extent[2], z),
      std::max(extent[3], x1), std::max(extent[4], y), std::max(extent[5], z) };
    const std::array<long, 2> rows[4] = { { y - 1, z }, { y + 1, z }, { y, z - 1 }, { y, z + 1 } };
    for (const auto& [ry, rz] : rows)
    {
      if (ry < 0 || ry >= ny || rz < 0 || rz >= nz)
      {
        continue;
      }
      const size_t next = static_cast<size_t>(nx) * (ry + static_cast<size_t>(ny) * rz);
      bool inRun = false;
      for (long xx = x0; xx <= x1; ++xx)
      {
        const bool o = open(next + xx);
        if (o && !inRun)
        {
          stack.push_back({ xx, ry, rz });
        }
        inRun = o;
      }
    }
  }
  return extent;
}

/// `image`'s float voxels as an ITK image that shares its buffer (no copy): the VTK image must
/// outlive the result, and the ITK filters only read it.
FloatImage::Pointer Wrap(vtkImageData* image)
{
  vtkDataArray* scalars = io::detail::CheckScalars(image, VTK_FLOAT, 1);
  auto out = FloatImage::New();
  io::detail::CopyFrameToITK(image, out.GetPointer());
  out->GetPixelContainer()->SetImportPointer(static_cast<float*>(scalars->GetVoidPointer(0)),
    static_cast<itk::SizeValueType>(scalars->GetNumberOfValues()), false);
  return out;
}

template <class TFilter>
detail::EvolutionOutput Run(TFilter* filter, const FloatImage* initial, const FloatImage* speed,
  const SegmentationParameters& p, const Progress& progress, const RunOptions& options,
  std::map<std::string, double>* phases, const detail::TextureMap* texture)
{
  filter->SetInput(initial);
  filter->SetFeatureImage(speed);
  filter->SetPropagationScaling(p.Propagation);
  filter->SetCurvatureScaling(p.Curvature);
  filter->SetNumberOfIterations(static_cast<unsigned int>(p.Iterations));
  filter->SetMaximumRMSError(p.RmsThreshold);
  filter->SetUseImageSpacing(true);
  detail::FrontConvergence<TFilter> convergence(filter, p.VolumeTolerance);
  const auto spacing = initial->GetSpacing();
  const double voxelMl = spacing[0] * spacing[1] * spacing[2] / 1000.0;
  long long initialVoxels = 0;
  for (size_t i = 0, n = initial->GetBufferedRegion().GetNumberOfPixels(); i < n; ++i)
  {
    initialVoxels += initial->GetBufferPointer()[i] <= 0.0f ? 1 : 0;
  }
  detail::FrontLeakWatch<TFilter> leak(filter, p.LeakGrowth,
    std::max<long long>(LeakMinimumVoxels, LeakMinimumGrowth * initialVoxels),
    p.MaximumVolumeMl > 0.0 ? static_cast<long long>(std::ceil(p.MaximumVolumeMl / voxelMl)) : 0,
    texture && !texture->Parenchyma.empty() ? texture : nullptr);
  // The checks count the whole box every ten iterations: progress and cancel within the counts.
  const auto tick = [filter, &progress] { detail::ReportFilterProgress(filter, progress); };
  convergence.SetTick(tick);
  leak.SetTick(tick);
  // Two layers each side of the zero level are what the curvature term's second derivatives
  // need; ITK's default (three) costs a third more per iteration for the same front.
  filter->SetNumberOfLayers(2);
  // The setup (the sparse field's layers, the advection field) ends with the first iteration.
  const auto start = std::chrono::steady_clock::now();
  // The speed and advection images are made here, before the filter's Update (which would make
  // them without progress): the advection field's derivative reports and can be cancelled.
  filter->AutoGenerateSpeedAdvectionOff();
  progress.CheckCancelled();
  auto* function = filter->GetSegmentationFunction();
  if (itk::Math::NotExactlyEquals(function->GetPropagationWeight(), 0))
  {
    filter->GenerateSpeedImage();
  }
  if (itk::Math::NotExactlyEquals(function->GetAdvectionWeight(), 0))
  {
    filter->GenerateAdvectionImage();
  }
  auto firstIteration = start;
  auto timer = itk::CStyleCommand::New();
  timer->SetClientData(&firstIteration);
  timer->SetCallback(
    [](itk::Object*, const itk::EventObject&, void* data)
    {
      auto* first = static_cast<std::chrono::steady_clock::time_point*>(data);
      if (*first == std::chrono::steady_clock::time_point{})
      {
        *first = std::chrono::steady_clock::now();
      }
    });
  firstIteration = {};
  const unsigned long timerTag = filter->AddObserver(itk::IterationEvent(), timer);
  detail::RunITKFilter(filter, progress, options, "level-set evolution");
  filter->RemoveObserver(timerTag);
  if (phases)
  {
    const auto end = std::chrono::steady_clock::now();
    if (firstIteration == std::chrono::steady_clock::time_point{})
    {
      firstIteration = end;
    }
    (*phases)["levelset_setup"] += std::chrono::duration<double>(firstIteration - start).count();
    (*phases)["iterations"] += std::chrono::duration<double>(end - firstIteration).count();
  }
  const auto t0 = std::chrono::steady_clock::now();
  detail::EvolutionOutput out;
  out.LevelSet = io::ITKToVTK<float>(filter->GetOutput());
  out.Iterations = static_cast<int>(filter->GetElapsedIterations());
  out.RmsChange = filter->GetRMSChange();
  out.Leak = leak.GetLeak();
  // The last front before the leak, in place of the leaked one.
  if (out.Leak &&
    leak.RestoreFrontBeforeLeak(static_cast<float*>(out.LevelSet->GetScalarPointer()),
      static_cast<size_t>(out.LevelSet->GetNumberOfPoints())))
  {
    out.Iterations = out.Leak->Iteration;
  }
  detail::AddPhaseSeconds(phases, "output", t0);
  return out;
}
} // namespace

namespace detail
{
void AddPhaseSeconds(std::map<std::string, double>* phases, const char* name,
  std::chrono::steady_clock::time_point since)
{
  if (phases)
  {
    (*phases)[name] +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  }
}

bool FloodsInitialFront(const SegmentationParameters& parameters)
{
  // Only an inflating edge front is flooded: a shrinking one (negative balloon) starts from the
  // bubbles as given, and a region speed's flood crosses thin class borders that its front does
  // not (in the fluid-level phantom the gas front stops at the gas-fluid interface, the flood
  // runs on into the fluid), so region modes start from the bubbles too.
  return parameters.Propagation > 0.0 && parameters.UsesEdgeSpeed();
}

Flood FloodLumen(vtkImageData* speedImage, const std::array<int, 6>& box,
  const std::vector<Seed>& seeds, const Progress& progress)
{
  const ImageGeometry g = io::GetGeometry(speedImage);
  Flood out;
  out.Box = box;
  const std::array<long, 6> extent =
    ScanlineFill(static_cast<const float*>(speedImage->GetScalarPointer()), g.Size, InitialSpeed,
      SeedVoxels(g, seeds), out.Labels, progress);
  for (int a = 0; a < 3 && !out.Labels.empty(); ++a)
  {
    out.Extent[a] = box[a] + static_cast<int>(extent[a]);
    out.Extent[a + 3] = box[a] + static_cast<int>(extent[a + 3]);
  }
  return out;
}

std::optional<std::array<int, 6>> PredictFloodExtent(vtkImageData* volume,
  const SegmentationParameters& parameters, double intensityRange, const Progress& progress)
{
  // The volume averaged over blocks of about 2 sigma, smoothed by [1 2 1] along each axis, its
  // gradient by central differences, and the edge speed of that: close to the edge speed at a
  // fraction of the cost. The fill takes voxels down to a lower speed than the real flood, so
  // its box is if anything too large; the real flood checks it.
  const ImageGeometry g = io::GetGeometry(volume);
  std::array<int, 3> f{}, n{};
  for (int a = 0; a < 3; ++a)
  {
    f[a] = std::max(1, static_cast<int>(std::floor(2.0 * parameters.EdgeSigma / g.Spacing[a])));
    n[a] = (g.Size[a] + f[a] - 1) / f[a];
  }
  const size_t nx = n[0], ny = n[1], nz = n[2];
  const size_t count = nx * ny * nz;
  std::vector<float> coarse(count, 0.0f);
  std::vector<float> weight(count, 0.0f);
  vtkDataArray* scalars = volume->GetPointData()->GetScalars();
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro({
      const auto* in = static_cast<const VTK_TT*>(scalars->GetVoidPointer(0));
      const int nc = scalars->GetNumberOfComponents();
      size_t i = 0;
      for (int k = 0; k < g.Size[2]; ++k)
      {
        progress.Report(0.5 * k / g.Size[2]);
        for (int j = 0; j < g.Size[1]; ++j)
        {
          float* c = coarse.data() + nx * (j / f[1] + ny * static_cast<size_t>(k / f[2]));
          float* w = weight.data() + (c - coarse.data());
          for (int x = 0, b = 0; x < g.Size[0]; ++x, ++i)
          {
            *c += static_cast<float>(in[i * nc]);
            *w += 1.0f;
            if (++b == f[0])
            {
              b = 0;
              ++c;
              ++w;
            }
          }
        }
      }
    });
    default:
      return std::nullopt;
  }
  for (size_t i = 0; i < count; ++i)
  {
    coarse[i] /= weight[i];
  }
  // [1 2 1] / 4 along each axis (the end voxels repeated), then the edge speed of the central
  // differences (one-sided at the ends).
  const size_t stride[3] = { 1, nx, nx * ny };
  std::vector<float> work(count);
  auto forEach = [&](double begin, auto&& body)
  {
    for (size_t k = 0, i = 0; k < nz; ++k)
    {
      progress.Report(begin + 0.1 * k / nz);
      for (size_t j = 0; j < ny; ++j)
      {
        for (size_t x = 0; x < nx; ++x, ++i)
        {
          const size_t t[3] = { x, j, k };
          body(i, t);
        }
      }
    }
  };
  for (int a = 0; a < 3; ++a)
  {
    const size_t last = static_cast<size_t>(n[a]) - 1;
    forEach(0.5 + 0.1 * a,
      [&](size_t i, const size_t* t)
      {
        const size_t lo = t[a] > 0 ? i - stride[a] : i;
        const size_t hi = t[a] < last ? i + stride[a] : i;
        work[i] = 0.25f * coarse[lo] + 0.5f * coarse[i] + 0.25f * coarse[hi];
      });
    coarse.swap(work);
  }
  // Speed >= PredictedSpeed where |grad| <= kappa (1 / PredictedSpeed - 1)^(1 / exponent).
  const double kappa = std::max(parameters.EdgeContrast * intensityRange, 1e-12);
  const double limit = kappa * std::pow(1.0 / PredictedSpeed - 1.0, 1.0 / parameters.EdgeExponent);
  const float limitSquared = static_cast<float>(limit * limit);
  float step[3];
  for (int a = 0; a < 3; ++a)
  {
    step[a] = static_cast<float>(f[a] * g.Spacing[a]);
  }
  forEach(0.8,
    [&](size_t i, const size_t* t)
    {
      float squared = 0.0f;
      for (int a = 0; a < 3; ++a)
      {
        const size_t lo = t[a] > 0 ? i - stride[a] : i;
        const size_t hi = t[a] + 1 < static_cast<size_t>(n[a]) ? i + stride[a] : i;
        const float d =
          hi == lo ? 0.0f : (coarse[hi] - coarse[lo]) / (step[a] * ((hi - lo) / stride[a]));
        squared += d * d;
      }
      work[i] = squared <= limitSquared ? 1.0f : 0.0f;
    });
  ImageGeometry cg = g;
  for (int a = 0; a < 3; ++a)
  {
    cg.Size[a] = n[a];
    cg.Spacing[a] = g.Spacing[a] * f[a];
  }
  // The coarse voxel (c) covers the fine voxels f c .. f c + f - 1, whose centre is at fine
  // index f c + (f - 1) / 2.
  const Eigen::Vector3d shift((f[0] - 1) / 2.0, (f[1] - 1) / 2.0, (f[2] - 1) / 2.0);
  const Eigen::Vector3d origin = g.IndexToPhysical(shift);
  cg.Origin = { origin[0], origin[1], origin[2] };
  std::vector<unsigned char> labels;
  const std::array<long, 6> extent = ScanlineFill(
    work.data(), cg.Size, 0.5f, SeedVoxels(cg, parameters.Seeds), labels, progress.Sub(0.9, 1.0));
  if (labels.empty())
  {
    return std::nullopt;
  }
  std::array<int, 6> box{};
  for (int a = 0; a < 3; ++a)
  {
    if (extent[a] == 0 || extent[a + 3] == n[a] - 1)
    {
      return std::nullopt; // leaked to the border, or too close to it to tell
    }
    box[a] = static_cast<int>(extent[a]) * f[a];
    box[a + 3] = std::min(g.Size[a] - 1, static_cast<int>(extent[a + 3] + 1) * f[a] - 1);
  }
  return box;
}

vtkSmartPointer<vtkImageData> InitialLevelSet(vtkImageData* speedImage,
  const std::array<int, 3>& first, const std::vector<Seed>& seeds, const Flood* flood,
  const Progress& progress, std::map<std::string, double>* phases)
{
  const auto t0 = std::chrono::steady_clock::now();
  const ImageGeometry g = io::GetGeometry(speedImage);
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(g.Size.data());
  io::SetGeometry(image, g);
  image->AllocateScalars(VTK_FLOAT, 1);
  float* phi = static_cast<float*>(image->GetScalarPointer());
  const size_t nx = g.Size[0], ny = g.Size[1];
  std::fill_n(phi, g.NumberOfVoxels(), 0.5f);
  if (flood && !flood->Labels.empty())
  {
    // The flood's labels where its box and this one overlap.
    const std::array<int, 6>& fb = flood->Box;
    const size_t fx = fb[3] - fb[0] + 1, fy = fb[4] - fb[1] + 1;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::max(first[a], fb[a]);
      hi[a] = std::min(first[a] + g.Size[a] - 1, fb[a + 3]);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
    {
      progress.Report(0.0);
      for (int j = lo[1]; j <= hi[1]; ++j)
      {
        const unsigned char* in = flood->Labels.data() +
          (static_cast<size_t>(lo[0] - fb[0]) + fx * ((j - fb[1]) + fy * (k - fb[2])));
        float* out = phi +
          (static_cast<size_t>(lo[0] - first[0]) + nx * ((j - first[1]) + ny * (k - first[2])));
        for (int i = lo[0]; i <= hi[0]; ++i, ++in, ++out)
        {
          *out = *in ? -0.5f : 0.5f;
        }
      }
    }
  }
  // The bubbles, each over the voxels of its bounding box only.
  for (const Seed& seed : seeds)
  {
    const Eigen::Vector3d centre(seed.Point[0], seed.Point[1], seed.Point[2]);
    int lo[3], hi[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a)
    {
      // An axis-aligned cube around the bubble, mapped to index space through the direction.
      double l = std::numeric_limits<double>::infinity(), h = -l;
      for (int c = 0; c < 8; ++c)
      {
        Eigen::Vector3d corner = centre;
        for (int b = 0; b < 3; ++b)
        {
          corner[b] += ((c >> b) & 1) ? seed.Radius : -seed.Radius;
        }
        const double mapped = g.PhysicalToIndex(corner)[a];
        l = std::min(l, mapped);
        h = std::max(h, mapped);
      }
      lo[a] = static_cast<int>(std::max(0.0, std::floor(l)));
      hi[a] = static_cast<int>(std::min<double>(g.Size[a] - 1, std::ceil(h)));
      empty = empty || hi[a] < lo[a];
    }
    if (empty)
    {
      continue;
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
    {
      progress.Report(0.0);
      for (int j = lo[1]; j <= hi[1]; ++j)
      {
        for (int i = lo[0]; i <= hi[0]; ++i)
        {
          if ((g.IndexToPhysical(Eigen::Vector3d(i, j, k)) - centre).squaredNorm() <=
            seed.Radius * seed.Radius)
          {
            phi[i + nx * (j + ny * static_cast<size_t>(k))] = -0.5f;
          }
        }
      }
    }
  }
  AddPhaseSeconds(phases, "initial_front", t0);
  if (flood)
  {
    const auto t1 = std::chrono::steady_clock::now();
    DescendToEdge(static_cast<const float*>(speedImage->GetScalarPointer()), g.Size, phi, progress);
    AddPhaseSeconds(phases, "descent", t1);
  }
  return image;
}

EvolutionOutput Evolve(vtkImageData* speedImage, vtkImageData* initialLevelSet,
  const SegmentationParameters& parameters, const Progress& progress, const RunOptions& options,
  std::map<std::string, double>* phases, const TextureMap* texture)
{
  try
  {
    FloatImage::Pointer speed = Wrap(speedImage);
    FloatImage::Pointer initial = Wrap(initialLevelSet);
    if (parameters.UsesEdgeSpeed())
    {
      using GAC = ReportingSetup<
        itk::GeodesicActiveContourLevelSetImageFilter<FloatImage, FloatImage, float>>;
      auto filter = GAC::New();
      auto function = EdgeFunction::New();
      function->SetReporting(progress.Sub(0.0, 0.05), options);
      filter->SetSegmentationFunction(function);
      filter->SetAdvectionScaling(parameters.Advection);
      return Run(filter.GetPointer(), initial, speed, parameters, progress.Sub(0.05, 1.0), options,
        phases, texture);
    }
    auto filter = ReportingSetup<RegionCompetitionFilter>::New();
    filter->SetAdvectionScaling(0.0);
    return Run(filter.GetPointer(), initial, speed, parameters, progress, options, phases, texture);
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(std::string("segmentation: level-set evolution failed: ") + e.GetDescription());
  }
}
} // namespace detail

} // namespace segmentation
} // namespace lumen
