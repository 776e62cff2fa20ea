// The front's last step onto the lumen's edge at the voxels' own partial volume. A threshold
// front stops where the (pre-smoothed) intensity crosses the band's bound, which for a bound
// near the lumen's own value (the airway's -930 HU against air at -1000) lies inside the edge:
// a voxel half lumen and half wall has the value half-way between the two, far above the bound.
// On the converged front, each voxel is put inside when its raw value is on the lumen's side of the
// half-way value between the lumen (the median inside the front) and the wall next to it (the
// highest value outside the front within two voxels), and outside otherwise: the edge at half the
// step, as a full-width-at-half-maximum edge is placed. Where no wall is seen (less than
// MinimumContrast above the lumen) the voxel is left as it is. Each pass moves the front by at most
// one voxel; a wall stops it (its voxels are above half-way), and so does a front with no wall
// within two voxels (lung parenchyma directly outside it).
#ifndef lumenPartialVolume_h
#define lumenPartialVolume_h

#include "lumenProgress.h"

class vtkImageData;

namespace lumen
{
namespace segmentation
{
namespace detail
{

struct PartialVolumeChange
{
  long long Added = 0;
  long long Removed = 0;
  double LumenValue = 0.0; ///< median of the raw values inside the converged front
};

/// Moves the front of `mask` (unsigned char, 1 inside) and `levelSet` (float, negative inside,
/// the same grid as `volume`) to the half-way values of `volume`, within `passes` voxels.
PartialVolumeChange MoveFrontToHalfWay(vtkImageData* volume, vtkImageData* mask,
  vtkImageData* levelSet, double minimumContrast, int passes, const Progress& progress = {});

} // namespace detail
} // namespace segmentation
} // namespace lumen

#endif
