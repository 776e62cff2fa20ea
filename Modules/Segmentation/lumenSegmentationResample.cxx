#include "lumenSegmentationResample.h"

#include "lumenError.h"

#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumen
{
namespace segmentation
{
namespace
{

/// A copy of `image`'s scalars with an identity direction: vtkImageReslice works in the grid's
/// own (index x spacing + origin) space, which is where both grids line up once they share
/// origin and direction.
vtkSmartPointer<vtkImageData> WithoutDirection(vtkImageData* image)
{
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->ShallowCopy(image);
  vtkNew<vtkMatrix3x3> identity;
  copy->SetDirectionMatrix(identity);
  return copy;
}

vtkSmartPointer<vtkImageData> Reslice(vtkImageData* image, const double origin[3],
  const double spacing[3], const int extent[6], bool linear, double outside)
{
  vtkNew<vtkImageReslice> reslice;
  reslice->SetInputData(WithoutDirection(image));
  reslice->SetOutputSpacing(spacing[0], spacing[1], spacing[2]);
  reslice->SetOutputOrigin(origin[0], origin[1], origin[2]);
  reslice->SetOutputExtent(extent);
  reslice->SetInterpolationMode(linear ? VTK_RESLICE_LINEAR : VTK_RESLICE_NEAREST);
  reslice->SetBackgroundLevel(outside);
  reslice->Update();
  auto output = vtkSmartPointer<vtkImageData>::New();
  output->ShallowCopy(reslice->GetOutput());
  output->SetDirectionMatrix(image->GetDirectionMatrix());
  return output;
}

} // namespace

vtkSmartPointer<vtkImageData> ResampleIsotropic(vtkImageData* image, double mm, bool linear)
{
  if (!(mm > 0.0) || !std::isfinite(mm))
  {
    throw ParameterError("resample_mm " + std::to_string(mm) + " must be > 0");
  }
  int dims[3];
  image->GetDimensions(dims);
  const double* spacing = image->GetSpacing();
  const double target[3] = { mm, mm, mm };
  int extent[6] = { 0, 0, 0, 0, 0, 0 };
  for (int axis = 0; axis < 3; ++axis)
  {
    // The same physical box: from the first voxel centre to the last.
    const double length = (dims[axis] - 1) * spacing[axis];
    extent[2 * axis + 1] = std::max(0, static_cast<int>(std::floor(length / mm + 1e-6)));
  }
  return Reslice(image, image->GetOrigin(), target, extent, linear, 0.0);
}

vtkSmartPointer<vtkImageData> ResampleOntoGrid(
  vtkImageData* image, vtkImageData* grid, double outside)
{
  int dims[3];
  grid->GetDimensions(dims);
  const int extent[6] = { 0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1 };
  return Reslice(image, grid->GetOrigin(), grid->GetSpacing(), extent, true, outside);
}

} // namespace segmentation
} // namespace lumen
