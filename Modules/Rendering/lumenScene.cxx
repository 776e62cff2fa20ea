#include "lumenScene.h"

#include "lumenChunkedActors.h"
#include "lumenCoverageStudy.h"
#include "lumenError.h"
#include "lumenLappedTextureActors.h"
#include "lumenMucosaShader.h"
#include "lumenVolumeIO.h"
#include "vtkLumenPathCuller.h"
#include "vtkLumenReducedResolutionPass.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkCullerCollection.h>
#include <vtkDataArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkImageShrink3D.h>
#include <vtkLight.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkQuadricClustering.h>
#include <vtkRenderer.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lumen
{
namespace rendering
{

namespace
{

vtkSmartPointer<vtkPolyData> WithNormals(vtkPolyData* mesh)
{
  if (mesh->GetPointData()->GetNormals())
  {
    return mesh;
  }
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();
  normals->Update();
  return normals->GetOutput();
}

vtkSmartPointer<vtkActor> MeshActor(vtkPolyData* mesh, double r, double g, double b)
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(mesh);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  actor->GetProperty()->SetSpecular(0.2);
  actor->GetProperty()->SetSpecularPower(20.0);
  return actor;
}

vtkDataArray* PathArray(vtkPolyData* path, const char* name, int components)
{
  vtkDataArray* array = std::string(name) == "Normals" ? path->GetPointData()->GetNormals()
                                                       : path->GetPointData()->GetArray(name);
  if (!array || array->GetNumberOfComponents() != components ||
    array->GetNumberOfTuples() != path->GetNumberOfPoints())
  {
    throw Error(std::string("path: no '") + name +
      "' point array (a path written by lumen path or lumen run has ArcLength, Tangent and "
      "Normals)");
  }
  return array;
}

/// True when every edge of `surface`'s polygons is shared by exactly two of them.
bool IsClosed(vtkPolyData* surface)
{
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * static_cast<size_t>(surface->GetNumberOfPolys()));
  auto it = vtk::TakeSmartPointer(surface->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    for (vtkIdType k = 0; k < size; ++k)
    {
      const auto a = static_cast<std::uint64_t>(ids[k]);
      const auto b = static_cast<std::uint64_t>(ids[(k + 1) % size]);
      edges.push_back(std::min(a, b) << 32 | std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size(); i += 2)
  {
    if (i + 1 >= edges.size() || edges[i] != edges[i + 1] ||
      (i + 2 < edges.size() && edges[i + 2] == edges[i]))
    {
      return false;
    }
  }
  return !edges.empty();
}

/// Six times the volume the triangles of `mesh` enclose, positive when they wind
/// counter-clockwise seen from outside. A lapped texture's overlay cells (Layer 1, copies of
/// base cells) are left out.
double SignedVolume6(vtkPolyData* mesh)
{
  double volume = 0.0;
  vtkDataArray* layer = mesh->GetCellData()->GetArray("Layer");
  const vtkIdType firstPoly = mesh->GetNumberOfVerts() + mesh->GetNumberOfLines();
  vtkIdType cell = firstPoly;
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell)
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    if (layer && cell < layer->GetNumberOfTuples() && layer->GetComponent(cell, 0) != 0.0)
    {
      continue;
    }
    Eigen::Vector3d p[3];
    mesh->GetPoint(ids[0], p[0].data());
    for (vtkIdType k = 1; k + 1 < size; ++k)
    {
      mesh->GetPoint(ids[k], p[1].data());
      mesh->GetPoint(ids[k + 1], p[2].data());
      volume += p[0].dot(p[1].cross(p[2]));
    }
  }
  return volume;
}

void AddLamp(vtkRenderer* renderer, double fieldOfView)
{
  // The endoscope's own lamp at the tip: a spotlight along the view whose light falls off with
  // distance (half at 50 mm), so near wall is bright and the far lumen dark, as in an endoscope.
  vtkNew<vtkLight> lamp;
  lamp->SetLightTypeToHeadlight();
  lamp->PositionalOn();
  lamp->SetConeAngle(std::min(85.0, 0.5 * fieldOfView + 25.0));
  lamp->SetExponent(0.5);
  lamp->SetAttenuationValues(1.0, 0.01, 0.0);
  renderer->AddLight(lamp);
}

} // namespace

const char* ViewName(View view)
{
  switch (view)
  {
    case View::Model:
      return "model";
    case View::External:
      return "external";
    case View::Internal:
      return "internal";
    case View::Walk:
      return "walk";
  }
  return "?";
}

std::vector<std::string> ViewNames()
{
  return { "model", "external", "internal", "walk" };
}

View ParseView(const std::string& name, const std::string& key)
{
  for (View view : { View::Model, View::External, View::Internal, View::Walk })
  {
    if (name == ViewName(view))
    {
      return view;
    }
  }
  throw ParameterError(
    key, "unknown view '" + name + "' (views: model, external, internal, walk, unfolded)");
}

vtkSmartPointer<vtkPolyData> ExtractBones(vtkImageData* volume, double threshold, int triangles)
{
  if (!volume || volume->GetNumberOfScalarComponents() != 1 ||
    volume->GetScalarType() == VTK_UNSIGNED_CHAR || volume->GetScalarRange()[1] < threshold)
  {
    return nullptr;
  }
  const ImageGeometry geometry = io::GetGeometry(volume);
  vtkNew<vtkImageData> indexImage;
  indexImage->ShallowCopy(volume);
  indexImage->SetOrigin(0.0, 0.0, 0.0);
  indexImage->SetSpacing(1.0, 1.0, 1.0);
  indexImage->SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1);
  int factors[3];
  for (int a = 0; a < 3; ++a)
  {
    factors[a] = std::max(1, static_cast<int>(std::floor(2.0 / geometry.Spacing[a])));
  }
  vtkNew<vtkImageShrink3D> shrink;
  shrink->SetInputData(indexImage);
  shrink->SetShrinkFactors(factors);
  shrink->AveragingOn();
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputConnection(shrink->GetOutputPort());
  contour->SetValue(0, threshold);
  contour->ComputeNormalsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  vtkPolyData* iso = contour->GetOutput();
  if (iso->GetNumberOfPolys() == 0)
  {
    return nullptr;
  }
  // Index space (of the shrunk grid, whose origin and spacing the filter kept) -> physical.
  vtkPoints* points = iso->GetPoints();
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    const Eigen::Vector3d p = geometry.IndexToPhysical(Eigen::Vector3d(x[0], x[1], x[2]));
    points->SetPoint(i, p.data());
  }
  vtkSmartPointer<vtkPolyData> bones = iso;
  if (iso->GetNumberOfPolys() > triangles)
  {
    vtkNew<vtkQuadricClustering> cluster;
    cluster->SetInputData(iso);
    const double ratio = std::sqrt(static_cast<double>(triangles) / iso->GetNumberOfPolys());
    const int divisions = std::clamp(static_cast<int>(256 * ratio), 16, 512);
    cluster->SetNumberOfDivisions(divisions, divisions, divisions);
    cluster->Update();
    bones = cluster->GetOutput();
  }
  return WithNormals(bones);
}

Scene::Scene(SceneData data, const SceneOptions& options)
  : Data(std::move(data))
  , Options(options)
{
  if (!(options.FieldOfView >= 30.0 && options.FieldOfView <= 170.0))
  {
    throw ParameterError(
      "fov", std::to_string(options.FieldOfView) + " is outside [30, 170] degrees");
  }
  if (options.MovingResolutionFactor < 1 || options.MovingResolutionFactor > 8)
  {
    throw ParameterError("moving_resolution_factor",
      std::to_string(options.MovingResolutionFactor) + " is outside [1, 8]");
  }
  if (!this->Data.Surface || this->Data.Surface->GetNumberOfPolys() == 0)
  {
    throw Error("surface: no triangles to draw");
  }
  this->Data.Surface = WithNormals(this->Data.Surface);
  this->Data.Model = this->Data.Model ? WithNormals(this->Data.Model) : this->Data.Surface;
  if (this->Data.Textured && !this->Data.Textured->GetPointData()->GetTCoords())
  {
    throw Error("textured surface: no texture coordinates (write it with lumen texture)");
  }
  if (this->Data.Textured && !this->Data.Texture)
  {
    throw Error("textured surface: no texture image to map");
  }
  if (this->Data.Path)
  {
    if (this->Data.Path->GetNumberOfPoints() < 2)
    {
      throw Error("path: fewer than two samples");
    }
    PathArray(this->Data.Path, "Tangent", 3);
    PathArray(this->Data.Path, "Normals", 3);
    // A camera outside the surface shows the lumen's outside, not a view of the organ.
    CheckPathInside(this->Data.Surface, this->Data.Path);
    this->Walk = std::make_unique<WalkThrough>(this->Data.Path);
  }
  this->Bones = this->Data.Bones
    ? this->Data.Bones
    : ExtractBones(this->Data.Volume, options.BoneThreshold, options.BoneTriangles);
  this->BuildActors();
}

Scene::~Scene() = default;

void Scene::BuildActors()
{
  // A mucosa pink for the lumen, ivory for bone, green for the path.
  // The model view looks at the closed surface from outside: the faces turned away are hidden
  // behind the near ones, so culling them halves the work at no cost to the picture.
  this->ModelActor = MeshActor(this->Data.Model, 0.85, 0.55, 0.5);
  this->ModelActor->GetProperty()->BackfaceCullingOn();
  this->SurfaceActor = MeshActor(this->Data.Surface, 0.85, 0.55, 0.5);
  if (this->Options.TranslucentLumen)
  {
    this->SurfaceActor->GetProperty()->SetOpacity(0.35);
  }
  if (this->Bones)
  {
    this->BonesActor = MeshActor(this->Bones, 0.93, 0.9, 0.8);
  }
  if (this->Data.Path)
  {
    vtkNew<vtkPolyData> line;
    line->SetPoints(this->Data.Path->GetPoints());
    line->SetLines(this->Data.Path->GetLines());
    vtkNew<vtkTubeFilter> tube;
    tube->SetInputData(line);
    tube->SetRadius(0.8);
    tube->SetNumberOfSides(12);
    tube->CappingOn();
    tube->Update();
    this->PathActor = MeshActor(tube->GetOutput(), 0.1, 0.85, 0.2);
  }
  if (this->Data.Textured)
  {
    this->InsideActors = MakeLappedTextureActors(this->Data.Textured, this->Data.Texture);
  }
  else
  {
    auto actor = MeshActor(this->Data.Surface, 1.0, 1.0, 1.0);
    ApplyMucosaShader(actor);
    this->InsideActors = { actor };
  }
  // From inside a closed surface every line of sight first meets the wall from inside, on a
  // face turned away from the camera: the faces turned towards it (the outside of the wall
  // beyond a bend, or across a fold) are all hidden, so culling them leaves the picture as it
  // is and halves what the rasteriser fills.
  const bool closed = IsClosed(this->Data.Surface);
  // Inside actors: one mesh (the textured one, or the surface for the shader).
  vtkPolyData* inside = this->Data.Textured ? this->Data.Textured : this->Data.Surface;
  const double volume = closed ? SignedVolume6(inside) : 0.0;
  // Inside the lumen the endoscope sees a small part of the wall: chunks let the renderer
  // cull the rest.
  std::vector<vtkSmartPointer<vtkActor>> chunks;
  for (auto& actor : this->InsideActors)
  {
    actor->GetProperty()->SetAmbient(0.1);
    // Counter-clockwise seen from outside (VTK's front faces) is the outside of the wall.
    actor->GetProperty()->SetFrontfaceCulling(volume > 0.0);
    actor->GetProperty()->SetBackfaceCulling(volume < 0.0);
    for (auto& chunk : ChunkActor(actor, this->Options.TrianglesPerChunk))
    {
      chunks.push_back(chunk);
    }
  }
  this->InsideActors = chunks;
  if (this->Data.Path)
  {
    this->Culler = vtkSmartPointer<vtkLumenPathCuller>::New();
    this->Culler->SetInput(this->Data.Surface, this->Data.Path, this->InsideActors);
  }
}

void Scene::ShowSeen(const std::vector<unsigned char>* seen)
{
  vtkPolyDataMapper* mapper = vtkPolyDataMapper::SafeDownCast(this->SurfaceActor->GetMapper());
  if (!seen)
  {
    mapper->SetInputData(this->Data.Surface);
    mapper->ScalarVisibilityOff();
    return;
  }
  const vtkIdType cells = this->Data.Surface->GetNumberOfCells();
  if (static_cast<vtkIdType>(seen->size()) != cells)
  {
    throw Error("coverage: " + std::to_string(seen->size()) + " seen flags for a surface of " +
      std::to_string(cells) + " cells");
  }
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("SeenColour");
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(cells);
  unsigned char* rgb = colours->GetPointer(0);
  for (vtkIdType i = 0; i < cells; ++i)
  {
    const bool s = (*seen)[static_cast<size_t>(i)] != 0;
    rgb[3 * i + 0] = s ? 217 : 60;
    rgb[3 * i + 1] = s ? 140 : 110;
    rgb[3 * i + 2] = s ? 128 : 230;
  }
  auto coloured = vtkSmartPointer<vtkPolyData>::New();
  coloured->ShallowCopy(this->Data.Surface);
  coloured->GetCellData()->SetScalars(colours);
  mapper->SetInputData(coloured);
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
}

vtkSmartPointer<vtkActor> Scene::PathAhead(double arcLength) const
{
  // The route ahead as a line from 5 mm in front of the camera to the path's end: on the
  // camera's own path it starts at the centre of the view and bends with the lumen.
  vtkPolyData* path = this->Data.Path;
  vtkDataArray* arc = PathArray(path, "ArcLength", 1);
  vtkNew<vtkPoints> points;
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
  {
    if (arc->GetComponent(i, 0) >= arcLength + 5.0)
    {
      points->InsertNextPoint(path->GetPoint(i));
    }
  }
  vtkNew<vtkPolyData> line;
  line->SetPoints(points);
  vtkNew<vtkCellArray> cells;
  cells->InsertNextCell(points->GetNumberOfPoints());
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    cells->InsertCellPoint(i);
  }
  line->SetLines(cells);
  auto actor = MeshActor(line, 0.2, 1.0, 0.3);
  actor->GetProperty()->SetLineWidth(3.0);
  actor->GetProperty()->LightingOff();
  return actor;
}

double Scene::GetPathLength() const
{
  if (!this->Data.Path)
  {
    return 0.0;
  }
  vtkDataArray* arc = PathArray(this->Data.Path, "ArcLength", 1);
  return arc->GetComponent(arc->GetNumberOfTuples() - 1, 0);
}

CameraPose Scene::PathPose(double arcLength) const
{
  if (!this->Walk)
  {
    throw ParameterError("path", "this view needs a walk-through path");
  }
  const double length = this->GetPathLength();
  if (!(arcLength >= 0.0 && arcLength <= length))
  {
    throw ParameterError("at",
      std::to_string(arcLength) + " mm is outside the path (0 .. " + std::to_string(length) +
        " mm)");
  }
  return this->Walk->GetFramePose(arcLength);
}

void Scene::PlaceEndoscope(vtkRenderer* renderer, const CameraPose& pose) const
{
  vtkCamera* camera = renderer->GetActiveCamera();
  ApplyPose(pose, camera, 10.0);
  camera->SetViewAngle(this->Options.FieldOfView);
  camera->SetClippingRange(0.2, 1000.0);
}

void Scene::ShowInside(vtkRenderer* renderer, const CameraPose& pose) const
{
  renderer->RemoveAllViewProps();
  renderer->RemoveAllLights();
  this->SetMoving(renderer, false);
  renderer->SetBackground(0.0, 0.0, 0.0);
  for (const auto& actor : this->InsideActors)
  {
    renderer->AddActor(actor);
  }
  if (this->Culler)
  {
    renderer->RemoveCuller(this->Culler);
    renderer->AddCuller(this->Culler);
  }
  AddLamp(renderer, this->Options.FieldOfView);
  this->PlaceEndoscope(renderer, pose);
}

void Scene::SetMoving(vtkRenderer* renderer, bool moving) const
{
  if (!renderer)
  {
    return;
  }
  lumen::rendering::SetMoving(renderer, moving, this->Options.MovingResolutionFactor);
}

void Scene::ShowFromFront(vtkRenderer* renderer, vtkActor* main) const
{
  // Seen from the front (anterior, -Y in LPS), head up (+Z).
  double bounds[6];
  main->GetBounds(bounds);
  const Eigen::Vector3d centre(
    0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5]));
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  const Eigen::Vector3d eye = centre - Eigen::Vector3d(0.0, 1000.0, 0.0);
  camera->SetPosition(eye.data());
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCamera(bounds);
  renderer->ResetCameraClippingRange();
}

void Scene::Show(View view, vtkRenderer* renderer, double arcLength) const
{
  renderer->RemoveAllViewProps();
  renderer->RemoveAllLights();
  this->SetMoving(renderer, false);
  if (this->Culler)
  {
    renderer->RemoveCuller(this->Culler);
  }
  renderer->SetBackground(0.0, 0.0, 0.0);
  switch (view)
  {
    case View::Model:
      renderer->AddActor(this->ModelActor);
      renderer->SetBackground(0.12, 0.12, 0.16);
      renderer->AutomaticLightCreationOn();
      this->ShowFromFront(renderer, this->ModelActor);
      return;
    case View::External:
      renderer->AddActor(this->SurfaceActor);
      if (this->BonesActor)
      {
        renderer->AddActor(this->BonesActor);
      }
      if (this->PathActor)
      {
        renderer->AddActor(this->PathActor);
      }
      renderer->SetBackground(0.12, 0.12, 0.16);
      renderer->AutomaticLightCreationOn();
      this->ShowFromFront(renderer, this->BonesActor ? this->BonesActor : this->SurfaceActor);
      return;
    case View::Internal:
    case View::Walk:
      this->ShowInside(renderer, this->PathPose(arcLength));
      if (view == View::Walk)
      {
        renderer->AddActor(this->PathAhead(arcLength));
      }
      return;
  }
}

} // namespace rendering
} // namespace lumen
