// The texture rule of the leak watch (lumenLevelSetLeak.h; not installed, no ITK): a front that
// leaks out of a lumen through a thin wall or a partial-volume gap enters tissue that the speed
// admits (an intensity band set too wide takes in the lung parenchyma, the fat around a bowel)
// but whose intensities are not the lumen's. The lumen's intensities are learned from the voxels
// inside the seeds' bubbles: their median and robust spread (1.4826 times the median absolute
// deviation, the noise of a smooth lumen). A voxel is unlike the lumen when its intensity lies
// more than `leak_texture` spreads from that median and the speed there is positive (the front
// may go there; the wall beyond a lumen's edge has negative speed). A voxel's texture is
// parenchyma rather than lumen when most of the voxels of its neighbourhood (TextureRadiusMm
// each side, at least one voxel) are unlike the lumen: deep in a smooth lumen none are, at its
// edge the wall does not count and only the partial-volume shell does, in the lung all are, and
// so in a bronchus thinner than the neighbourhood that runs through the lung. Made once per
// working box, over the box's voxels (a few passes of running sums).
#ifndef lumenLeakTexture_h
#define lumenLeakTexture_h

#include "lumenSegmentation.h"

#include <vector>

class vtkImageData;

namespace lumen
{
namespace segmentation
{
namespace detail
{

/// Half the side (mm) of a voxel's neighbourhood along each axis.
constexpr double TextureRadiusMm = 3.0;

/// The lumen's intensities inside a seed's bubble (the mean of the components of a
/// multi-component volume).
struct LumenIntensity
{
  double Median = 0.0;
  double Spread = 0.0; ///< 1.4826 x the median absolute deviation, floored (see LearnLumen)
  long long Voxels = 0;
};

/// The voxels of `region` inside the seed's bubble (its nearest voxel when it holds none);
/// Voxels 0 when the bubble is outside the region. The spread is at least a thousandth of the
/// region's intensity range, so a noise-free lumen does not make every other value unlike it.
LumenIntensity LearnLumen(vtkImageData* region, const Seed& seed);

struct TextureMap
{
  /// Per voxel of the region: 1 where most of the neighbourhood is unlike the lumen.
  std::vector<unsigned char> Parenchyma;
  std::vector<LumenIntensity> Lumen; ///< of each seed whose bubble reaches the region
  /// The voxels of a ball of TextureRadiusMm: a check that adds fewer voxels of parenchyma
  /// texture has not yet entered a region of it.
  long long BallVoxels = 0;
};

/// The map on `region` (the volume's voxels of the working box) and `speed` (its speed image,
/// same grid); empty Parenchyma when no bubble reaches the region or the grids differ. Reports
/// progress; throws lumen::CancelledError when cancelled.
TextureMap MapTexture(vtkImageData* region, vtkImageData* speed, const std::vector<Seed>& seeds,
  double leakTexture, const Progress& progress = {});

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
