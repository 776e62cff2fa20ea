#include "lumenUnfoldedDisplay.h"

#include "lumenError.h"

#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

namespace lumen
{
namespace rendering
{

vtkSmartPointer<vtkImageData> TintUnseen(
  const UnfoldedView& view, const std::vector<unsigned char>& seen)
{
  vtkDataArray* cells = view.Image->GetPointData()->GetArray("CellId");
  vtkDataArray* colours = view.Image->GetPointData()->GetScalars();
  if (!cells || !colours || colours->GetNumberOfComponents() < 3)
  {
    throw Error("unfolded view: no CellId or Colour array to tint");
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->CopyStructure(view.Image);
  auto tinted = vtkSmartPointer<vtkUnsignedCharArray>::New();
  tinted->DeepCopy(colours);
  tinted->SetName("Colour");
  const vtkIdType n = tinted->GetNumberOfTuples();
  const int components = tinted->GetNumberOfComponents();
  unsigned char* rgb = tinted->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const auto cell = static_cast<vtkIdType>(cells->GetComponent(i, 0));
    if (cell < 0)
    {
      continue;
    }
    if (cell >= static_cast<vtkIdType>(seen.size()))
    {
      throw Error("unfolded view: the seen flags (" + std::to_string(seen.size()) +
        ") do not cover wall cell " + std::to_string(cell));
    }
    if (!seen[static_cast<size_t>(cell)])
    {
      unsigned char* p = rgb + i * components;
      p[0] = static_cast<unsigned char>(std::min(255.0, 0.5 * p[0] + 127.5));
      p[1] = static_cast<unsigned char>(0.5 * p[1]);
      p[2] = static_cast<unsigned char>(0.5 * p[2]);
    }
  }
  image->GetPointData()->SetScalars(tinted);
  return image;
}

vtkSmartPointer<vtkImageActor> ShowUnfoldedImage(vtkImageData* image, vtkRenderer* renderer)
{
  renderer->RemoveAllViewProps();
  renderer->RemoveAllLights();
  renderer->SetBackground(0.05, 0.05, 0.07);
  auto actor = vtkSmartPointer<vtkImageActor>::New();
  actor->SetInputData(image);
  actor->InterpolateOff();
  actor->GetProperty()->SetInterpolationTypeToNearest();
  renderer->AddActor(actor);
  double bounds[6];
  image->GetBounds(bounds);
  const double cx = 0.5 * (bounds[0] + bounds[1]);
  const double cy = 0.5 * (bounds[2] + bounds[3]);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(cx, cy, 0.0);
  camera->SetPosition(cx, cy, 1000.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  // Fit the whole image: half its height, or half its width over the viewport's aspect.
  const double aspect = renderer->GetTiledAspectRatio();
  const double halfWidth = 0.5 * (bounds[1] - bounds[0] + 1.0);
  const double halfHeight = 0.5 * (bounds[3] - bounds[2] + 1.0);
  camera->SetParallelScale(std::max(halfHeight, aspect > 0 ? halfWidth / aspect : halfWidth));
  renderer->ResetCameraClippingRange();
  return actor;
}

bool PickTexel(const UnfoldedView& view, vtkRenderer* renderer, int x, int y, int& column, int& row)
{
  renderer->SetDisplayPoint(x, y, 0.0);
  renderer->DisplayToWorld();
  double world[4];
  renderer->GetWorldPoint(world);
  if (world[3] != 0.0)
  {
    for (int k = 0; k < 3; ++k)
    {
      world[k] /= world[3];
    }
  }
  double origin[3], spacing[3];
  view.Image->GetOrigin(origin);
  view.Image->GetSpacing(spacing);
  column = static_cast<int>(std::lround((world[0] - origin[0]) / spacing[0]));
  row = static_cast<int>(std::lround((world[1] - origin[1]) / spacing[1]));
  return column >= 0 && column < view.Columns && row >= 0 && row < view.Rows;
}

} // namespace rendering
} // namespace lumen
