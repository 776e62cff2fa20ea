// Hand-over between the segmentation's translation units (not installed, no ITK): the speed image
// of a box with a given intensity range, the initial front and the level-set evolution on a speed
// image.
#ifndef lumenSegmentationInternal_h
#define lumenSegmentationInternal_h

#include "lumenSegmentation.h"

#include <chrono>
#include <map>
#include <string>

namespace lumen
{
namespace segmentation
{
namespace detail
{

/// Adds the wall seconds since `since` to `phases[name]` (no-op without a table).
void AddPhaseSeconds(std::map<std::string, double>* phases, const char* name,
  std::chrono::steady_clock::time_point since);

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

/// The initial front on `speed`'s grid (float, -0.5 inside, +0.5 outside): the seeds' bubbles,
/// plus, when `flood` and the edge front inflates, the voxels connected to their centres through
/// a clearly positive speed and the speed's valley beyond them.
vtkSmartPointer<vtkImageData> InitialLevelSet(vtkImageData* speed,
  const SegmentationParameters& parameters, bool flood,
  std::map<std::string, double>* phases = nullptr);

/// Evolves the level set from `initial` (on `speed`'s grid) until the front stops moving
/// (lumenLevelSetConvergence.h), the RMS change falls below its threshold or the iteration limit.
EvolutionOutput Evolve(vtkImageData* speed, vtkImageData* initial,
  const SegmentationParameters& parameters, const Progress& progress, const RunOptions& options,
  std::map<std::string, double>* phases = nullptr);

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
