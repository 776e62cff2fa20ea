// Hand-over between the segmentation's translation units (not installed, no ITK): the speed image
// of a box with a given intensity range, and the level-set evolution on a speed image.
#ifndef lumenSegmentationInternal_h
#define lumenSegmentationInternal_h

#include "lumenSegmentation.h"

namespace lumen
{
namespace segmentation
{
namespace detail
{

/// Speed image of `region`; the edge contrast is relative to `intensityRange` (max - min of the
/// whole volume, so a box and the whole volume get the same speed); the cluster mixture is fitted
/// to samples of `sampleSource` (the whole volume).
vtkSmartPointer<vtkImageData> ComputeSpeed(vtkImageData* region, vtkImageData* sampleSource,
  const SegmentationParameters& parameters, double intensityRange, const Progress& progress,
  const RunOptions& options);

struct EvolutionOutput
{
  vtkSmartPointer<vtkImageData> LevelSet;
  int Iterations = 0;
  double RmsChange = 0.0;
};

/// Evolves the level set from the seeds' bubbles on `speed`'s grid.
EvolutionOutput Evolve(vtkImageData* speed, const SegmentationParameters& parameters,
  const Progress& progress, const RunOptions& options);

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
