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
#include "lumenSegmentationInternal.h"

#include <itkConnectedThresholdImageFilter.h>
#include <itkGeodesicActiveContourLevelSetFunction.h>
#include <itkGeodesicActiveContourLevelSetImageFilter.h>
#include <itkImageRegionIteratorWithIndex.h>
#include <itkSegmentationLevelSetFunction.h>
#include <itkSegmentationLevelSetImageFilter.h>

#include <vtkImageData.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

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

protected:
  EdgeFunction() = default;
  ~EdgeFunction() override = default;
};

/// The speed above which a voxel is taken into the initial front: well inside the lumen for the
/// edge speed (g = 0.5 where the gradient equals the contrast) and for the region speeds (a
/// posterior of 0.75, or a quarter ramp inside a threshold bound).
constexpr float InitialSpeed = 0.5f;

/// Grows the inside of `phi` (-0.5 inside, +0.5 outside, on `speed`'s grid) from its border down
/// the speed: a face neighbour joins while its speed is positive and lower than that of the voxel
/// it is reached from. This stops at the speed's valley, which is the wall for the edge speed
/// (where the advection term pulls the front) and the class border for a region speed, so the
/// front starts at the wall rather than where the speed first drops below InitialSpeed.
void DescendToEdge(const FloatImage* speed, float* phi)
{
  const auto size = speed->GetBufferedRegion().GetSize();
  const long nx = static_cast<long>(size[0]), ny = static_cast<long>(size[1]),
             nz = static_cast<long>(size[2]);
  const float* s = speed->GetBufferPointer();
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
  for (const long i : queue)
  {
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

/// The bubbles plus, when `flood`, the voxels connected to a bubble's centre through speed >=
/// InitialSpeed and the valley beyond them (DescendToEdge), as a level set of -0.5 inside and
/// +0.5 outside (the sparse field rebuilds its layers from the zero crossing).
FloatImage::Pointer InitialFront(const FloatImage* speed, const std::vector<Seed>& seeds,
  bool flood, std::map<std::string, double>* phases)
{
  auto t0 = std::chrono::steady_clock::now();
  using Connected = itk::ConnectedThresholdImageFilter<FloatImage, FloatImage>;
  auto connected = Connected::New();
  connected->SetInput(speed);
  connected->SetLower(InitialSpeed);
  connected->SetUpper(std::numeric_limits<float>::max());
  connected->SetReplaceValue(1.0f);
  connected->SetConnectivity(Connected::FaceConnectivity);
  const auto region = speed->GetBufferedRegion();
  for (const Seed& seed : seeds)
  {
    FloatImage::PointType x;
    for (int a = 0; a < 3; ++a)
    {
      x[a] = seed.Point[a];
    }
    FloatImage::IndexType index;
    if (speed->TransformPhysicalPointToIndex(x, index) && speed->GetPixel(index) >= InitialSpeed)
    {
      connected->AddSeed(index);
    }
  }
  FloatImage::Pointer grown;
  if (flood && !connected->GetSeeds().empty())
  {
    connected->Update();
    grown = connected->GetOutput();
  }
  detail::AddPhaseSeconds(phases, "flood", t0);
  auto image = FloatImage::New();
  image->CopyInformation(speed);
  image->SetRegions(region);
  image->Allocate();
  float* phi = image->GetBufferPointer();
  const size_t n = region.GetNumberOfPixels();
  if (grown)
  {
    const float* flood = grown->GetBufferPointer();
    for (size_t i = 0; i < n; ++i)
    {
      phi[i] = flood[i] > 0.0f ? -0.5f : 0.5f;
    }
  }
  else
  {
    std::fill_n(phi, n, 0.5f);
  }
  // The bubbles, each over the voxels of its bounding box only.
  const auto size = region.GetSize();
  for (const Seed& seed : seeds)
  {
    itk::ContinuousIndex<double, 3> mapped;
    FloatImage::PointType corner;
    itk::ImageRegion<3> box = region;
    bool empty = false;
    for (int a = 0; a < 3; ++a)
    {
      // An axis-aligned cube around the bubble, mapped to index space through the direction.
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int c = 0; c < 8; ++c)
      {
        for (int b = 0; b < 3; ++b)
        {
          corner[b] = seed.Point[b] + (((c >> b) & 1) ? seed.Radius : -seed.Radius);
        }
        speed->TransformPhysicalPointToContinuousIndex(corner, mapped);
        lo = std::min(lo, mapped[a]);
        hi = std::max(hi, mapped[a]);
      }
      const auto first = std::max<long>(region.GetIndex(a), static_cast<long>(std::floor(lo)));
      const auto last = std::min<long>(
        region.GetIndex(a) + static_cast<long>(size[a]) - 1, static_cast<long>(std::ceil(hi)));
      empty = empty || last < first;
      box.SetIndex(a, first);
      box.SetSize(a, empty ? 0 : static_cast<itk::SizeValueType>(last - first + 1));
    }
    if (empty)
    {
      continue;
    }
    itk::ImageRegionIteratorWithIndex<FloatImage> it(image, box);
    FloatImage::PointType x;
    for (; !it.IsAtEnd(); ++it)
    {
      image->TransformIndexToPhysicalPoint(it.GetIndex(), x);
      const double dx = x[0] - seed.Point[0];
      const double dy = x[1] - seed.Point[1];
      const double dz = x[2] - seed.Point[2];
      if (dx * dx + dy * dy + dz * dz <= seed.Radius * seed.Radius)
      {
        it.Set(-0.5f);
      }
    }
  }
  if (flood)
  {
    t0 = std::chrono::steady_clock::now();
    DescendToEdge(speed, phi);
    detail::AddPhaseSeconds(phases, "descent", t0);
  }
  return image;
}

template <class TFilter>
detail::EvolutionOutput Run(TFilter* filter, const FloatImage* initial, const FloatImage* speed,
  const SegmentationParameters& p, const Progress& progress, const RunOptions& options,
  std::map<std::string, double>* phases)
{
  filter->SetInput(initial);
  filter->SetFeatureImage(speed);
  filter->SetPropagationScaling(p.Propagation);
  filter->SetCurvatureScaling(p.Curvature);
  filter->SetNumberOfIterations(static_cast<unsigned int>(p.Iterations));
  filter->SetMaximumRMSError(p.RmsThreshold);
  filter->SetUseImageSpacing(true);
  detail::FrontConvergence<TFilter> convergence(filter, p.VolumeTolerance);
  // Two layers each side of the zero level are what the curvature term's second derivatives
  // need; ITK's default (three) costs a third more per iteration for the same front.
  filter->SetNumberOfLayers(2);
  // The setup (the sparse field's layers, the advection field) ends with the first iteration.
  const auto start = std::chrono::steady_clock::now();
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

vtkSmartPointer<vtkImageData> InitialLevelSet(vtkImageData* speedImage,
  const SegmentationParameters& parameters, bool flood, std::map<std::string, double>* phases)
{
  try
  {
    // Only an inflating edge front is flooded: a shrinking one (negative balloon) starts from the
    // bubbles as given, and a region speed's flood crosses thin class borders that its front
    // does not (in the fluid-level phantom the gas front stops at the gas-fluid interface, the
    // flood runs on into the fluid), so region modes start from the bubbles too.
    flood = flood && parameters.Propagation > 0.0 && parameters.Mode == "edge";
    auto t0 = std::chrono::steady_clock::now();
    FloatImage::Pointer speed = io::VTKToITK<float>(speedImage);
    AddPhaseSeconds(phases, "conversion", t0);
    FloatImage::Pointer front = InitialFront(speed, parameters.Seeds, flood, phases);
    t0 = std::chrono::steady_clock::now();
    vtkSmartPointer<vtkImageData> out = io::ITKToVTK<float>(front);
    AddPhaseSeconds(phases, "conversion", t0);
    return out;
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(std::string("segmentation: initial front failed: ") + e.GetDescription());
  }
}

EvolutionOutput Evolve(vtkImageData* speedImage, vtkImageData* initialLevelSet,
  const SegmentationParameters& parameters, const Progress& progress, const RunOptions& options,
  std::map<std::string, double>* phases)
{
  try
  {
    const auto t0 = std::chrono::steady_clock::now();
    FloatImage::Pointer speed = io::VTKToITK<float>(speedImage);
    FloatImage::Pointer initial = io::VTKToITK<float>(initialLevelSet);
    AddPhaseSeconds(phases, "conversion", t0);
    if (parameters.Mode == "edge")
    {
      using GAC = itk::GeodesicActiveContourLevelSetImageFilter<FloatImage, FloatImage, float>;
      auto filter = GAC::New();
      filter->SetSegmentationFunction(EdgeFunction::New());
      filter->SetAdvectionScaling(parameters.Advection);
      return Run(filter.GetPointer(), initial, speed, parameters, progress, options, phases);
    }
    auto filter = RegionCompetitionFilter::New();
    filter->SetAdvectionScaling(0.0);
    return Run(filter.GetPointer(), initial, speed, parameters, progress, options, phases);
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(std::string("segmentation: level-set evolution failed: ") + e.GetDescription());
  }
}
} // namespace detail

} // namespace segmentation
} // namespace lumen
