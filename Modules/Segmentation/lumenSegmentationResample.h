// Optional resampling around a segmentation (issue: segmentation, "optional resampling"): a
// volume with thin slices or fine in-plane pixels is resampled to a coarser isotropic grid, the
// level set evolves there (fewer voxels, a front that moves in fewer iterations), and the level
// set is interpolated back onto the input's grid, where the mask is its negative part. Origin
// and direction are kept, so physical points (seeds, meshes) mean the same on both grids.
#ifndef lumenSegmentationResample_h
#define lumenSegmentationResample_h

#include <vtkSmartPointer.h>

class vtkImageData;

namespace lumen
{
namespace segmentation
{

/// `image` on a grid of isotropic spacing `mm` (> 0) covering the same physical box, with the
/// same origin and direction. Linear interpolation (`linear`) or nearest neighbour (labels).
/// Works on any number of components.
vtkSmartPointer<vtkImageData> ResampleIsotropic(vtkImageData* image, double mm, bool linear);

/// `image` interpolated (linearly) onto the grid of `grid`, whose origin and direction must be
/// `image`'s (as ResampleIsotropic made it). Points outside `image` take `outside`.
vtkSmartPointer<vtkImageData> ResampleOntoGrid(
  vtkImageData* image, vtkImageData* grid, double outside);

} // namespace segmentation
} // namespace lumen

#endif
