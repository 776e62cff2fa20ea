#include "lumenCameraMarker.h"

#include "lumenError.h"
#include "lumenParse.h"
#include "lumenRenderWindow.h"
#include "lumenScene.h"

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTexture.h>
#include <vtkTexturedActor2D.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Geometry>

namespace lumen
{
namespace rendering
{

namespace
{

/// The frustum in the camera's own axes (x forward, y up, z right): apex at the origin, the far
/// square at x = size, the up tab above its upper edge. Cell colours: yellow sides, red tab.
vtkSmartPointer<vtkPolyData> Frustum(double size)
{
  const double h = 0.6 * size;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->InsertNextPoint(0.0, 0.0, 0.0);
  points->InsertNextPoint(size, h, h);
  points->InsertNextPoint(size, h, -h);
  points->InsertNextPoint(size, -h, -h);
  points->InsertNextPoint(size, -h, h);
  points->InsertNextPoint(size, h, 0.5 * h);
  points->InsertNextPoint(size, h, -0.5 * h);
  points->InsertNextPoint(size, 1.6 * h, 0.0);
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  colours->SetName("Colours");
  const vtkIdType faces[7][3] = { { 0, 1, 2 }, { 0, 2, 3 }, { 0, 3, 4 }, { 0, 4, 1 }, { 1, 3, 2 },
    { 1, 4, 3 }, { 5, 6, 7 } };
  for (int f = 0; f < 7; ++f)
  {
    polys->InsertNextCell(3, faces[f]);
    if (f < 6)
    {
      colours->InsertNextTuple3(255, 220, 40);
    }
    else
    {
      colours->InsertNextTuple3(230, 40, 30);
    }
  }
  auto frustum = vtkSmartPointer<vtkPolyData>::New();
  frustum->SetPoints(points);
  frustum->SetPolys(polys);
  frustum->GetCellData()->SetScalars(colours);
  return frustum;
}

} // namespace

CameraMarker::CameraMarker(double size)
  : Size(size)
{
  if (!(size > 0.0) || !std::isfinite(size))
  {
    throw ParameterError(
      "size", "the camera marker needs a size > 0 mm, got " + FormatNumber(size));
  }
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(Frustum(size));
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  this->Actor = vtkSmartPointer<vtkActor>::New();
  this->Actor->SetMapper(mapper);
  this->Actor->GetProperty()->SetAmbient(0.5);
  this->Actor->GetProperty()->SetDiffuse(0.6);
  this->Actor->GetProperty()->BackfaceCullingOff();
  this->Actor->PickableOff();
  this->SetPose(CameraPose{});
}

CameraMarker::~CameraMarker() = default;

vtkActor* CameraMarker::GetActor() const
{
  return this->Actor;
}

void CameraMarker::SetPose(const CameraPose& pose)
{
  // The orientation maps the camera's axes to the world: it is the actor's rotation.
  const Eigen::Matrix3d rotation = pose.Orientation.normalized().toRotationMatrix();
  vtkNew<vtkMatrix4x4> matrix;
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      matrix->SetElement(r, c, rotation(r, c));
    }
    matrix->SetElement(r, 3, pose.Position[r]);
  }
  this->Actor->SetUserMatrix(matrix);
}

void ShowMiniMap(const Scene& scene, vtkRenderer* renderer)
{
  renderer->RemoveAllViewProps();
  renderer->RemoveAllLights();
  renderer->AutomaticLightCreationOn();
  renderer->TexturedBackgroundOff();
  renderer->SetBackground(0.08, 0.08, 0.1);
  vtkNew<vtkPolyDataMapper> modelMapper;
  modelMapper->SetInputData(scene.GetModel());
  modelMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> model;
  model->SetMapper(modelMapper);
  model->GetProperty()->SetColor(0.85, 0.55, 0.5);
  model->GetProperty()->SetOpacity(0.35);
  model->GetProperty()->BackfaceCullingOn();
  model->PickableOff();
  renderer->AddActor(model);
  if (vtkPolyData* path = scene.GetPath())
  {
    vtkNew<vtkPolyData> line;
    line->SetPoints(path->GetPoints());
    line->SetLines(path->GetLines());
    vtkNew<vtkPolyDataMapper> pathMapper;
    pathMapper->SetInputData(line);
    pathMapper->ScalarVisibilityOff();
    vtkNew<vtkActor> pathActor;
    pathActor->SetMapper(pathMapper);
    pathActor->GetProperty()->SetColor(0.1, 0.85, 0.2);
    pathActor->GetProperty()->SetLineWidth(2.0);
    pathActor->GetProperty()->LightingOff();
    pathActor->PickableOff();
    renderer->AddActor(pathActor);
  }
  // From the front (anterior, -P), head up, as the external view.
  double bounds[6];
  model->GetBounds(bounds);
  const Eigen::Vector3d centre(
    0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5]));
  const Eigen::Vector3d eye = centre - Eigen::Vector3d(0.0, 1000.0, 0.0);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  camera->SetPosition(eye.data());
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCamera(bounds);
  renderer->ResetCameraClippingRange();
}

vtkSmartPointer<vtkImageData> RenderMiniMapPicture(const Scene& scene, int width, int height)
{
  vtkSmartPointer<vtkRenderWindow> window = NewOffscreenRenderWindow(width, height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  ShowMiniMap(scene, renderer);
  vtkSmartPointer<vtkImageData> picture = CaptureWindow(window);
  window->Finalize(); // frees this context's buffers now, not at some later Delete
  return picture;
}

void ShowMiniMapPicture(
  const Scene& scene, vtkRenderer* renderer, vtkImageData* picture, vtkRenderer* over)
{
  vtkRenderWindow* window = renderer->GetRenderWindow();
  if (!window || !over || over == renderer)
  {
    throw Error("the mini-map's picture needs its renderer in a window and another renderer "
                "over it for the marker");
  }
  ShowMiniMap(scene, renderer);
  vtkActorCollection* actors = renderer->GetActors();
  actors->InitTraversal();
  while (vtkActor* actor = actors->GetNextActor())
  {
    actor->VisibilityOff(); // kept, so the camera's clipping range still spans the model
  }
  // The picture on a quad over the whole viewport, made once: a textured background would be
  // drawn through an actor, mapper and shader that vtkOpenGLRenderer builds again every frame.
  vtkNew<vtkPoints> corners;
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetNumberOfComponents(2);
  for (const auto& c : { std::array<double, 2>{ 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } })
  {
    corners->InsertNextPoint(c[0], c[1], 0.0);
    tcoords->InsertNextTuple2(c[0], c[1]);
  }
  vtkNew<vtkCellArray> quad;
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  quad->InsertNextCell(4, ids);
  vtkNew<vtkPolyData> polygon;
  polygon->SetPoints(corners);
  polygon->SetPolys(quad);
  polygon->GetPointData()->SetTCoords(tcoords);
  vtkNew<vtkCoordinate> normalized;
  normalized->SetCoordinateSystemToNormalizedViewport();
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(polygon);
  mapper->SetTransformCoordinate(normalized);
  vtkNew<vtkTexture> texture;
  texture->SetInputData(picture);
  texture->InterpolateOff(); // one texel per pixel: the picture as it was drawn
  vtkNew<vtkTexturedActor2D> image;
  image->SetMapper(mapper);
  image->SetTexture(texture);
  image->PickableOff();
  renderer->AddViewProp(image);
  // The marker's renderer: the next layer, the same viewport and camera; it keeps the colours
  // below it and draws over the picture.
  window->SetNumberOfLayers(std::max(window->GetNumberOfLayers(), renderer->GetLayer() + 2));
  over->RemoveAllViewProps();
  over->SetLayer(renderer->GetLayer() + 1);
  over->SetViewport(renderer->GetViewport());
  over->SetActiveCamera(renderer->GetActiveCamera());
  over->InteractiveOff();
  if (!window->HasRenderer(over))
  {
    window->AddRenderer(over);
  }
}

} // namespace rendering
} // namespace lumen
