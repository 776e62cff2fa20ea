// The level-set evolution: ITK's geodesic active contour for edge speed, and for threshold and
// cluster speed in [-1, 1] the region-competition form ITK-SNAP uses (propagation by the speed
// itself, curvature with unit weight rather than the speed, so a negative speed does not
// roughen the front). The initial level set is the signed distance (mm) to the seeds' bubbles.
#include "lumenError.h"
#include "lumenITKProgress.h"
#include "lumenITKVTKBridge.h"
#include "lumenSegmentationInternal.h"

#include <itkGeodesicActiveContourLevelSetImageFilter.h>
#include <itkImageRegionIteratorWithIndex.h>
#include <itkSegmentationLevelSetFunction.h>
#include <itkSegmentationLevelSetImageFilter.h>

#include <vtkImageData.h>

#include <algorithm>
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

/// Signed distance (mm) to the union of the bubbles: min over seeds of |x - c| - r.
FloatImage::Pointer InitialLevelSet(const FloatImage* speed, const std::vector<Seed>& seeds)
{
  auto image = FloatImage::New();
  image->CopyInformation(speed);
  image->SetRegions(speed->GetBufferedRegion());
  image->Allocate();
  itk::ImageRegionIteratorWithIndex<FloatImage> it(image, image->GetBufferedRegion());
  FloatImage::PointType x;
  for (; !it.IsAtEnd(); ++it)
  {
    image->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    double best = std::numeric_limits<double>::infinity();
    for (const Seed& seed : seeds)
    {
      const double dx = x[0] - seed.Point[0];
      const double dy = x[1] - seed.Point[1];
      const double dz = x[2] - seed.Point[2];
      best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz) - seed.Radius);
    }
    it.Set(static_cast<float>(best));
  }
  return image;
}

template <class TFilter>
detail::EvolutionOutput Run(TFilter* filter, const FloatImage* initial, const FloatImage* speed,
  const SegmentationParameters& p, const Progress& progress, const RunOptions& options)
{
  filter->SetInput(initial);
  filter->SetFeatureImage(speed);
  filter->SetPropagationScaling(p.Propagation);
  filter->SetCurvatureScaling(p.Curvature);
  filter->SetNumberOfIterations(static_cast<unsigned int>(p.Iterations));
  filter->SetMaximumRMSError(p.RmsThreshold);
  filter->SetUseImageSpacing(true);
  // Volume convergence: every 10 iterations count the inside voxels of the evolving level set;
  // when the count moved by less than VolumeTolerance over 20 iterations, end the run by
  // lowering the iteration limit to the iterations done.
  struct Watch
  {
    TFilter* Filter;
    double Tolerance;
    std::vector<long long> Counts;
  } watch{ filter, p.VolumeTolerance, {} };
  auto command = itk::CStyleCommand::New();
  command->SetClientData(&watch);
  command->SetCallback(
    [](itk::Object*, const itk::EventObject&, void* data)
    {
      auto* w = static_cast<Watch*>(data);
      const auto iterations = w->Filter->GetElapsedIterations();
      if (w->Tolerance <= 0.0 || iterations == 0 || iterations % 10 != 0)
      {
        return;
      }
      const FloatImage* phi = w->Filter->GetOutput();
      const float* v = phi->GetBufferPointer();
      long long inside = 0;
      for (size_t i = 0, n = phi->GetBufferedRegion().GetNumberOfPixels(); i < n; ++i)
      {
        inside += v[i] <= 0.0f ? 1 : 0;
      }
      w->Counts.push_back(inside);
      const size_t c = w->Counts.size();
      if (c >= 3 &&
        std::abs(w->Counts[c - 1] - w->Counts[c - 3]) <= w->Tolerance * static_cast<double>(inside))
      {
        w->Filter->SetNumberOfIterations(iterations);
      }
    });
  const unsigned long tag = filter->AddObserver(itk::IterationEvent(), command);
  detail::RunITKFilter(filter, progress, options, "level-set evolution");
  filter->RemoveObserver(tag);
  detail::EvolutionOutput out;
  out.LevelSet = io::ITKToVTK<float>(filter->GetOutput());
  out.Iterations = static_cast<int>(filter->GetElapsedIterations());
  out.RmsChange = filter->GetRMSChange();
  return out;
}
} // namespace

namespace detail
{
EvolutionOutput Evolve(vtkImageData* speedImage, const SegmentationParameters& parameters,
  const Progress& progress, const RunOptions& options)
{
  try
  {
    FloatImage::Pointer speed = io::VTKToITK<float>(speedImage);
    FloatImage::Pointer initial = InitialLevelSet(speed, parameters.Seeds);
    if (parameters.Mode == "edge")
    {
      using GAC = itk::GeodesicActiveContourLevelSetImageFilter<FloatImage, FloatImage, float>;
      auto filter = GAC::New();
      filter->SetAdvectionScaling(parameters.Advection);
      return Run(filter.GetPointer(), initial, speed, parameters, progress, options);
    }
    auto filter = RegionCompetitionFilter::New();
    filter->SetAdvectionScaling(0.0);
    return Run(filter.GetPointer(), initial, speed, parameters, progress, options);
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error(std::string("segmentation: level-set evolution failed: ") + e.GetDescription());
  }
}
} // namespace detail

} // namespace segmentation
} // namespace lumen
