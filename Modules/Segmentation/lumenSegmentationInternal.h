// Hand-over between the segmentation's translation units (not installed, no ITK): the speed image
// of a box with a given intensity range, the initial front and the level-set evolution on a speed
// image. Each takes a Progress and reports it at least every few milliseconds of its loops, so a
// cancel (CancelledError) is seen within that.
#ifndef lumenSegmentationInternal_h
#define lumenSegmentationInternal_h

#include "lumenSegmentation.h"

#include <array>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lumen
{
namespace segmentation
{
namespace detail
{

/// Segment() but for the joining of the pieces the seeds lie in (lumenSegmentationJoin.cxx).
SegmentationResult SegmentWithoutJoining(vtkImageData* volume,
  const SegmentationParameters& parameters, const Progress& progress, const RunOptions& options);

/// Adds the wall seconds since `since` to `phases[name]` (no-op without a table).
void AddPhaseSeconds(std::map<std::string, double>* phases, const char* name,
  std::chrono::steady_clock::time_point since);

/// Speed image of `region`; the edge contrast is relative to `intensityRange` (max - min of the
/// whole volume, so a box and the whole volume get the same speed); the cluster mixture is fitted
/// to samples of `sampleSource` (the whole volume).
vtkSmartPointer<vtkImageData> ComputeSpeed(vtkImageData* region, vtkImageData* sampleSource,
  const SegmentationParameters& parameters, double intensityRange, const Progress& progress,
  const RunOptions& options);

/// The rule of the leak watch (lumenLevelSetLeak.h) that saw a leak.
enum class LeakRule
{
  Growth,  ///< the volume grew explosively (leak_growth)
  Bound,   ///< the volume passed the organ's bound (maximum_volume_ml)
  Texture, ///< the front added voxels of parenchyma texture (leak_texture)
};

/// A leak as the evolution saw it (lumenLevelSetLeak.h): the iteration of the last front before
/// it (0: the leak was there at the first check, so no front before it was kept), the iteration
/// it was seen at, and the inside volumes (voxels) at those two checks.
struct LeakEvent
{
  int Iteration = 0;
  int DetectedIteration = 0;
  long long VoxelsBefore = 0;
  long long VoxelsAfter = 0;
  LeakRule Rule = LeakRule::Growth;
};

struct EvolutionOutput
{
  vtkSmartPointer<vtkImageData> LevelSet; ///< with a leak: the last front before it
  int Iterations = 0;
  double RmsChange = 0.0;
  std::optional<LeakEvent> Leak;
};

/// True when the initial front is flooded through the lumen (an inflating edge front).
bool FloodsInitialFront(const SegmentationParameters& parameters);

/// The voxels face-connected to a seed's centre through speed >= 0.5 (well inside the lumen:
/// g = 0.5 where the gradient equals the contrast), on the grid of a speed image of `Box`.
struct Flood
{
  std::vector<unsigned char> Labels; ///< 1 flooded, 0 not; empty when no seed's centre is as fast
  std::array<int, 6> Box{};          ///< the speed image's box (volume indices, inclusive)
  std::array<int, 6> Extent{};       ///< the flooded voxels' box (volume indices, inclusive)
};
Flood FloodLumen(vtkImageData* speed, const std::array<int, 6>& box, const std::vector<Seed>& seeds,
  const Progress& progress = {});

/// A cheap guess (a coarse grid, a simple gradient) of the box of FloodLumen's flood over the whole
/// `volume`'s edge speed, in volume indices; none when the guess reaches the volume's border
/// (it may leak) or no seed's centre is fast on the coarse grid.
std::optional<std::array<int, 6>> PredictFloodExtent(vtkImageData* volume,
  const SegmentationParameters& parameters, double intensityRange, const Progress& progress = {});

/// The initial front on `speed`'s grid (float, -0.5 inside, +0.5 outside; `first` is the volume
/// index of its first voxel): the seeds' bubbles, plus, with a `flood`, its voxels (where its box
/// overlaps this one) and the speed's valley beyond them.
vtkSmartPointer<vtkImageData> InitialLevelSet(vtkImageData* speed, const std::array<int, 3>& first,
  const std::vector<Seed>& seeds, const Flood* flood, const Progress& progress = {},
  std::map<std::string, double>* phases = nullptr);

/// Evolves the level set from `initial` (on `speed`'s grid) until the front stops moving
/// (lumenLevelSetConvergence.h), the RMS change falls below its threshold or the iteration limit,
/// or the leak watch sees a leak (lumenLevelSetLeak.h; its texture rule with `texture`, a map on
/// `speed`'s grid).
struct TextureMap;
EvolutionOutput Evolve(vtkImageData* speed, vtkImageData* initial,
  const SegmentationParameters& parameters, const Progress& progress, const RunOptions& options,
  std::map<std::string, double>* phases = nullptr, const TextureMap* texture = nullptr);

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
