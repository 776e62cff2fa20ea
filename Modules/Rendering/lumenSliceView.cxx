#include "lumenSliceView.h"

#include "lumenError.h"
#include "lumenParse.h"
#include "lumenVolumeIO.h"
#include "vtkLumenSliceOutline.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkImageReslice.h>
#include <vtkImageSlice.h>
#include <vtkImageSliceMapper.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

namespace lumen
{
namespace rendering
{

namespace
{

constexpr double Pi = 3.14159265358979323846;
/// The camera stands this far in front of the slice; the clipping range is a slab around it.
constexpr double CameraDistance = 500.0;

/// An unlit line actor drawn `offset` in front of the slice (so the image does not hide it).
vtkSmartPointer<vtkActor> LineActor(vtkPolyDataMapper* mapper, const Eigen::Vector3d& offset,
  double r, double g, double b, double width)
{
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetPosition(offset.x(), offset.y(), offset.z());
  actor->GetProperty()->SetColor(r, g, b);
  actor->GetProperty()->SetLineWidth(width);
  actor->GetProperty()->LightingOff();
  actor->PickableOff();
  return actor;
}

vtkSmartPointer<vtkPolyDataMapper> MapperOf(vtkPolyData* lines)
{
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(lines);
  return mapper;
}

/// Appends the segment a-b to `points` and `lines`.
void AddSegment(
  vtkPoints* points, vtkCellArray* lines, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const vtkIdType ids[2] = { points->InsertNextPoint(a.data()), points->InsertNextPoint(b.data()) };
  lines->InsertNextCell(2, ids);
}

/// Appends a closed circle of `segments` sides in the plane spanned by u and v.
void AddCircle(vtkPoints* points, vtkCellArray* lines, const Eigen::Vector3d& centre, double radius,
  const Eigen::Vector3d& u, const Eigen::Vector3d& v, int segments = 72)
{
  const vtkIdType first = points->GetNumberOfPoints();
  for (int k = 0; k < segments; ++k)
  {
    const double a = 2.0 * Pi * k / segments;
    const Eigen::Vector3d p = centre + radius * (std::cos(a) * u + std::sin(a) * v);
    points->InsertNextPoint(p.data());
  }
  lines->InsertNextCell(segments + 1);
  for (int k = 0; k <= segments; ++k)
  {
    lines->InsertCellPoint(first + k % segments);
  }
}

/// Replaces the geometry of `target` (so the mapper and actor keep pointing at it).
void SetLines(vtkPolyData* target, vtkPoints* points, vtkCellArray* lines)
{
  target->SetPoints(points);
  target->SetLines(lines);
  target->Modified();
}

Eigen::Matrix3d DirectionOf(vtkImageData* image)
{
  return io::GetGeometry(image).DirectionMatrix();
}

} // namespace

/// A vtkImageReslice that samples an image (any direction matrix) on the slice's grid: the image
/// is handed over with its direction folded out (identity), and the direction goes into the
/// reslice axes, which map the slice's plane coordinates to the image's unrotated frame.
struct SliceView::Resampler
{
  vtkNew<vtkImageData> Input;
  vtkNew<vtkImageReslice> Reslice;
  vtkNew<vtkMatrix4x4> Axes;
  Eigen::Matrix3d Direction = Eigen::Matrix3d::Identity();
  Eigen::Vector3d Origin = Eigen::Vector3d::Zero();

  Resampler(vtkImageData* image, const SliceView& view)
  {
    this->Input->ShallowCopy(image);
    this->Direction = DirectionOf(image);
    this->Origin = Eigen::Vector3d(image->GetOrigin());
    this->Input->SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1);
    this->Reslice->SetInputData(this->Input);
    this->Reslice->SetOutputDimensionality(2);
    this->Reslice->SetInterpolationModeToLinear();
    this->Reslice->SetBackgroundLevel(
      image->GetNumberOfScalarComponents() == 1 ? image->GetScalarRange()[0] : 0.0);
    const int columns =
      static_cast<int>(std::lround((view.Rectangle[1] - view.Rectangle[0]) / view.Spacing[0]));
    const int rows =
      static_cast<int>(std::lround((view.Rectangle[3] - view.Rectangle[2]) / view.Spacing[1]));
    this->Reslice->SetOutputOrigin(view.Rectangle[0], view.Rectangle[2], 0.0);
    this->Reslice->SetOutputSpacing(view.Spacing[0], view.Spacing[1], 1.0);
    this->Reslice->SetOutputExtent(0, columns, 0, rows, 0, 0);
    // In the image's unrotated frame p = O + D^T (w - O), and w = P0 + x right + y up.
    const Eigen::Matrix3d t = this->Direction.transpose();
    const Eigen::Vector3d axes[3] = { t * view.Right, t * view.Up, t * view.Normal };
    for (int c = 0; c < 3; ++c)
    {
      for (int r = 0; r < 3; ++r)
      {
        this->Axes->SetElement(r, c, axes[c][r]);
      }
    }
    this->Reslice->SetResliceAxes(this->Axes);
    this->SetPlaneOrigin(view.PlaneOrigin());
  }

  void SetPlaneOrigin(const Eigen::Vector3d& planeOrigin)
  {
    const Eigen::Vector3d o =
      this->Origin + this->Direction.transpose() * (planeOrigin - this->Origin);
    for (int r = 0; r < 3; ++r)
    {
      this->Axes->SetElement(r, 3, o[r]);
    }
    this->Axes->Modified();
  }
};

const char* SliceOrientationName(SliceOrientation orientation)
{
  switch (orientation)
  {
    case SliceOrientation::Axial:
      return "axial";
    case SliceOrientation::Coronal:
      return "coronal";
    case SliceOrientation::Sagittal:
      return "sagittal";
  }
  return "?";
}

std::vector<std::string> WindowLevelPresetNames()
{
  return { "lung", "soft-tissue", "bone", "auto" };
}

WindowLevel WindowLevelPreset(const std::string& name, vtkImageData* volume, const std::string& key)
{
  if (name == "lung")
  {
    return { 1500.0, -600.0 };
  }
  if (name == "soft-tissue")
  {
    return { 400.0, 40.0 };
  }
  if (name == "bone")
  {
    return { 1800.0, 400.0 };
  }
  if (name == "auto")
  {
    if (!volume || !volume->GetPointData()->GetScalars())
    {
      throw ParameterError(key, "'auto' takes the window from a volume, and there is none");
    }
    const double* range = volume->GetScalarRange();
    return { std::max(range[1] - range[0], 1e-6), 0.5 * (range[0] + range[1]) };
  }
  throw ParameterError(
    key, "unknown window/level preset '" + name + "' (presets: lung, soft-tissue, bone, auto)");
}

SliceView::SliceView(vtkImageData* volume, SliceOrientation orientation)
  : Orientation(orientation)
  , Volume(volume)
{
  int dims[3] = { 0, 0, 0 };
  if (volume)
  {
    volume->GetDimensions(dims);
  }
  if (!volume || dims[0] * dims[1] * dims[2] == 0 || !volume->GetPointData()->GetScalars())
  {
    throw Error(std::string(SliceOrientationName(orientation)) +
      " slice view: the volume is empty (no voxels to show)");
  }
  this->Colour = volume->GetNumberOfScalarComponents() >= 3;
  // The plane's axes: right and up on the screen, the normal toward the viewer (LPS).
  const Eigen::Vector3d L = Eigen::Vector3d::UnitX(), P = Eigen::Vector3d::UnitY(),
                        S = Eigen::Vector3d::UnitZ();
  switch (orientation)
  {
    case SliceOrientation::Axial: // from the feet: left on the right, anterior up
      this->Axis = S;
      this->Right = L;
      this->Up = -P;
      break;
    case SliceOrientation::Coronal: // from the front: left on the right, head up
      this->Axis = P;
      this->Right = L;
      this->Up = S;
      break;
    case SliceOrientation::Sagittal: // from the left: anterior on the left, head up
      this->Axis = L;
      this->Right = P;
      this->Up = S;
      break;
  }
  this->Normal = this->Right.cross(this->Up);
  this->BuildGrid(volume);
  this->Position = 0.5 * (this->Range[0] + this->Range[1]);
  this->LineOffset = 0.05 * std::min({ this->Spacing[0], this->Spacing[1], this->Spacing[2] });

  this->Renderer = vtkSmartPointer<vtkRenderer>::New();
  this->Renderer->SetBackground(0.0, 0.0, 0.0);
  this->Image = std::make_unique<Resampler>(volume, *this);
  vtkNew<vtkImageSliceMapper> mapper;
  mapper->SetInputConnection(this->Image->Reslice->GetOutputPort());
  mapper->BorderOn();
  this->ImageSlice = vtkSmartPointer<vtkImageSlice>::New();
  this->ImageSlice->SetMapper(mapper);
  this->ImageSlice->GetProperty()->SetInterpolationTypeToLinear();
  this->Renderer->AddViewProp(this->ImageSlice);
  if (this->Colour)
  {
    this->ImageSlice->GetProperty()->SetColorWindow(255.0);
    this->ImageSlice->GetProperty()->SetColorLevel(127.5);
  }
  else
  {
    // A CT: signed integers (HU) with air in them.
    const int type = volume->GetScalarType();
    const bool ct = (type == VTK_SHORT || type == VTK_INT || type == VTK_SIGNED_CHAR ||
                      type == VTK_LONG || type == VTK_LONG_LONG) &&
      volume->GetScalarRange()[0] < -500.0;
    this->SetWindowLevel(WindowLevelPreset(ct ? "soft-tissue" : "auto", volume));
  }

  this->Crosshair = vtkSmartPointer<vtkPolyData>::New();
  this->CameraLine = vtkSmartPointer<vtkPolyData>::New();
  this->SeedOutlines = vtkSmartPointer<vtkPolyData>::New();
  this->PointMarkers = vtkSmartPointer<vtkPolyData>::New();
  const Eigen::Vector3d offset = this->LineOffset * this->Normal;
  this->Renderer->AddActor(LineActor(MapperOf(this->Crosshair), offset, 0.2, 0.9, 0.3, 1.0));
  this->Renderer->AddActor(LineActor(MapperOf(this->CameraLine), offset, 1.0, 0.9, 0.1, 2.0));
  this->Renderer->AddActor(LineActor(MapperOf(this->SeedOutlines), offset, 0.2, 0.7, 1.0, 1.5));
  this->Renderer->AddActor(LineActor(MapperOf(this->PointMarkers), offset, 1.0, 0.3, 0.9, 2.0));
  vtkCamera* camera = this->Renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  camera->SetViewUp(this->Up.data());
  this->UpdatePlane();
  this->ResetCamera();
}

SliceView::~SliceView() = default;

void SliceView::BuildGrid(vtkImageData* volume)
{
  // The box of voxel centres in the world, projected on the plane's axes; the spacing along a
  // world axis is that of the index axis closest to it.
  const ImageGeometry geometry = io::GetGeometry(volume);
  const Eigen::Matrix3d direction = geometry.DirectionMatrix();
  const Eigen::Vector3d axes[3] = { this->Right, this->Up, this->Axis };
  double low[3] = { 1e300, 1e300, 1e300 }, high[3] = { -1e300, -1e300, -1e300 };
  for (int corner = 0; corner < 8; ++corner)
  {
    const Eigen::Vector3d index((corner & 1) ? geometry.Size[0] - 1 : 0,
      (corner & 2) ? geometry.Size[1] - 1 : 0, (corner & 4) ? geometry.Size[2] - 1 : 0);
    const Eigen::Vector3d x = geometry.IndexToPhysical(index);
    for (int a = 0; a < 3; ++a)
    {
      low[a] = std::min(low[a], axes[a].dot(x));
      high[a] = std::max(high[a], axes[a].dot(x));
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    Eigen::Index closest = 0;
    (direction.transpose() * axes[a]).cwiseAbs().maxCoeff(&closest);
    this->Spacing[static_cast<size_t>(a)] = geometry.Spacing[static_cast<size_t>(closest)];
  }
  this->Rectangle = { low[0], high[0], low[1], high[1] };
  this->Range = { low[2], high[2] };
}

Eigen::Vector3d SliceView::PlaneOrigin() const
{
  return this->Position * this->Axis;
}

vtkRenderer* SliceView::GetRenderer() const
{
  return this->Renderer;
}

void SliceView::SetWindowLevel(const WindowLevel& windowLevel)
{
  if (!(windowLevel.Window > 0.0) || !std::isfinite(windowLevel.Window) ||
    !std::isfinite(windowLevel.Level))
  {
    throw ParameterError("window",
      "must be a finite number > 0, got " + FormatNumber(windowLevel.Window) + " (level " +
        FormatNumber(windowLevel.Level) + ")");
  }
  if (this->Colour)
  {
    return;
  }
  this->ImageSlice->GetProperty()->SetColorWindow(windowLevel.Window);
  this->ImageSlice->GetProperty()->SetColorLevel(windowLevel.Level);
}

WindowLevel SliceView::GetWindowLevel() const
{
  return { this->ImageSlice->GetProperty()->GetColorWindow(),
    this->ImageSlice->GetProperty()->GetColorLevel() };
}

void SliceView::SetSlicePosition(double position)
{
  if (!std::isfinite(position))
  {
    throw ParameterError("slice_position", "must be a finite number of mm");
  }
  position = std::clamp(position, this->Range[0], this->Range[1]);
  if (position == this->Position)
  {
    return; // nothing to resample
  }
  this->Position = position;
  this->UpdatePlane();
}

void SliceView::SetCameraPose(const CameraPose& pose)
{
  this->Pose = pose;
  const double position = std::clamp(this->Axis.dot(pose.Position), this->Range[0], this->Range[1]);
  if (position != this->Position)
  {
    this->Position = position;
    this->UpdatePlane();
  }
  else
  {
    this->UpdateCrosshair();
  }
  this->FollowCrosshair();
}

void SliceView::UpdatePlane()
{
  const Eigen::Vector3d origin = this->PlaneOrigin();
  this->Image->SetPlaneOrigin(origin);
  if (this->Overlay)
  {
    this->Overlay->SetPlaneOrigin(origin);
  }
  // The image's plane coordinates (x, y, 0) -> the world: [right up normal | origin].
  vtkNew<vtkMatrix4x4> matrix;
  const Eigen::Vector3d columns[4] = { this->Right, this->Up, this->Normal, origin };
  for (int c = 0; c < 4; ++c)
  {
    for (int r = 0; r < 3; ++r)
    {
      matrix->SetElement(r, c, columns[c][r]);
    }
  }
  this->ImageSlice->SetUserMatrix(matrix);
  if (this->OverlaySlice)
  {
    // Between the image and the lines.
    vtkNew<vtkMatrix4x4> over;
    over->DeepCopy(matrix);
    for (int r = 0; r < 3; ++r)
    {
      over->SetElement(r, 3, origin[r] + 0.5 * this->LineOffset * this->Normal[r]);
    }
    this->OverlaySlice->SetUserMatrix(over);
  }
  if (this->Outline)
  {
    this->Outline->SetPosition(this->Position);
  }
  this->UpdateSeeds();
  this->UpdatePoints();
  this->UpdateCrosshair();
  // Keep the camera in front of the slice, its clipping range a slab around it.
  vtkCamera* camera = this->Renderer->GetActiveCamera();
  Eigen::Vector3d focal(camera->GetFocalPoint());
  focal += (this->Position - this->Axis.dot(focal)) * this->Axis;
  const Eigen::Vector3d eye = focal + CameraDistance * this->Normal;
  camera->SetFocalPoint(focal.data());
  camera->SetPosition(eye.data());
  camera->SetClippingRange(CameraDistance - 10.0, CameraDistance + 10.0);
}

void SliceView::UpdateSeeds()
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble(); // exactly on the plane
  vtkNew<vtkCellArray> lines;
  for (const auto& [centre, radius] : this->Seeds)
  {
    const double d = this->Axis.dot(centre) - this->Position;
    if (std::abs(d) < radius)
    {
      AddCircle(points, lines, centre - d * this->Axis, std::sqrt(radius * radius - d * d),
        this->Right, this->Up);
    }
  }
  SetLines(this->SeedOutlines, points, lines);
}

void SliceView::UpdatePoints()
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble(); // exactly on the plane
  vtkNew<vtkCellArray> lines;
  const double h = 0.5 * this->MarkerSize;
  const Eigen::Vector3d a = h * (this->Right + this->Up), b = h * (this->Right - this->Up);
  for (const Eigen::Vector3d& point : this->Points)
  {
    const double d = this->Axis.dot(point) - this->Position;
    if (std::abs(d) <= this->MarkerSize)
    {
      const Eigen::Vector3d c = point - d * this->Axis;
      AddSegment(points, lines, c - a, c + a);
      AddSegment(points, lines, c - b, c + b);
    }
  }
  SetLines(this->PointMarkers, points, lines);
}

void SliceView::UpdateCrosshair()
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble(); // exactly on the plane
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkPoints> cameraPoints;
  cameraPoints->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cameraLines;
  if (this->Pose)
  {
    const Eigen::Vector3d c =
      this->Pose->Position + (this->Position - this->Axis.dot(this->Pose->Position)) * this->Axis;
    const double x = this->Right.dot(c), y = this->Up.dot(c);
    const Eigen::Vector3d base = c - x * this->Right - y * this->Up;
    const double g = this->CrosshairGap;
    // Across the slice's rectangle, with a gap around the camera (where it would hide the wall).
    auto span = [&](const Eigen::Vector3d& along, const Eigen::Vector3d& across, double at,
                  double low, double high, double centre)
    {
      if (centre - g > low)
      {
        AddSegment(points, lines, base + at * across + low * along,
          base + at * across + (centre - g) * along);
      }
      if (centre + g < high)
      {
        AddSegment(points, lines, base + at * across + (centre + g) * along,
          base + at * across + high * along);
      }
    };
    span(this->Right, this->Up, y, this->Rectangle[0], this->Rectangle[1], x);
    span(this->Up, this->Right, x, this->Rectangle[2], this->Rectangle[3], y);
    // The view direction in the slice: its projection, CameraLineLength for a view in the plane.
    const Eigen::Vector3d d = this->Pose->Direction();
    const Eigen::Vector3d inPlane = d - d.dot(this->Axis) * this->Axis;
    if (inPlane.norm() > 0.05)
    {
      const Eigen::Vector3d tip = c + this->CameraLineLength * inPlane;
      AddSegment(cameraPoints, cameraLines, c, tip);
      const Eigen::Vector3d back = -inPlane.normalized();
      const Eigen::Vector3d side = this->Axis.cross(back);
      const double head = std::min(3.0, 0.5 * this->CameraLineLength * inPlane.norm());
      AddSegment(cameraPoints, cameraLines, tip, tip + head * (0.8 * back + 0.5 * side));
      AddSegment(cameraPoints, cameraLines, tip, tip + head * (0.8 * back - 0.5 * side));
    }
    else
    {
      AddCircle(cameraPoints, cameraLines, c, 1.5, this->Right, this->Up, 24);
    }
  }
  SetLines(this->Crosshair, points, lines);
  SetLines(this->CameraLine, cameraPoints, cameraLines);
}

void SliceView::FollowCrosshair()
{
  if (!this->Pose)
  {
    return;
  }
  vtkCamera* camera = this->Renderer->GetActiveCamera();
  const Eigen::Vector3d focal(camera->GetFocalPoint());
  const Eigen::Vector3d offset = this->Pose->Position - focal;
  const int* size = this->Renderer->GetRenderWindow() ? this->Renderer->GetSize() : nullptr;
  const double aspect =
    size && size[0] > 0 && size[1] > 0 ? static_cast<double>(size[0]) / size[1] : 1.0;
  const double halfHeight = camera->GetParallelScale();
  // Recentre when the crosshair is in the outer 10 % of the picture or beyond.
  if (std::abs(offset.dot(this->Right)) > 0.9 * halfHeight * aspect ||
    std::abs(offset.dot(this->Up)) > 0.9 * halfHeight)
  {
    const Eigen::Vector3d centre =
      focal + offset.dot(this->Right) * this->Right + offset.dot(this->Up) * this->Up;
    const Eigen::Vector3d eye = centre + CameraDistance * this->Normal;
    camera->SetFocalPoint(centre.data());
    camera->SetPosition(eye.data());
  }
}

void SliceView::ResetCamera()
{
  const double x = 0.5 * (this->Rectangle[0] + this->Rectangle[1]);
  const double y = 0.5 * (this->Rectangle[2] + this->Rectangle[3]);
  const Eigen::Vector3d centre = x * this->Right + y * this->Up + this->PlaneOrigin();
  const Eigen::Vector3d eye = centre + CameraDistance * this->Normal;
  vtkCamera* camera = this->Renderer->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  camera->SetPosition(eye.data());
  camera->SetViewUp(this->Up.data());
  camera->SetClippingRange(CameraDistance - 10.0, CameraDistance + 10.0);
  const int* size = this->Renderer->GetRenderWindow() ? this->Renderer->GetSize() : nullptr;
  const double aspect =
    size && size[0] > 0 && size[1] > 0 ? static_cast<double>(size[0]) / size[1] : 1.0;
  // Whole voxels: half a voxel beyond the centres on each side.
  const double width = this->Rectangle[1] - this->Rectangle[0] + this->Spacing[0];
  const double height = this->Rectangle[3] - this->Rectangle[2] + this->Spacing[1];
  camera->SetParallelScale(0.5 * std::max(height, width / aspect));
}

std::optional<Eigen::Vector3d> SliceView::Pick(int displayX, int displayY) const
{
  vtkRenderWindow* window = this->Renderer->GetRenderWindow();
  if (!window)
  {
    return std::nullopt;
  }
  this->Renderer->SetDisplayPoint(displayX, displayY, 0.0);
  this->Renderer->DisplayToWorld();
  const double* w = this->Renderer->GetWorldPoint();
  if (w[3] == 0.0)
  {
    return std::nullopt;
  }
  const Eigen::Vector3d world(w[0] / w[3], w[1] / w[3], w[2] / w[3]);
  // A parallel projection: the pixel's ray runs along the normal, so it meets the slice here.
  const Eigen::Vector3d point = world + (this->Position - this->Axis.dot(world)) * this->Axis;
  if (!io::GetGeometry(this->Volume).ContainsPhysical(point))
  {
    return std::nullopt;
  }
  return point;
}

void SliceView::SetSeeds(const std::vector<std::pair<Eigen::Vector3d, double>>& centresAndRadii)
{
  for (size_t i = 0; i < centresAndRadii.size(); ++i)
  {
    if (!(centresAndRadii[i].second > 0.0) || !centresAndRadii[i].first.allFinite())
    {
      throw ParameterError("seeds[" + std::to_string(i) + "]",
        "needs a finite centre and a radius > 0 mm, got radius " +
          FormatNumber(centresAndRadii[i].second));
    }
  }
  this->Seeds = centresAndRadii;
  this->UpdateSeeds();
}

void SliceView::SetPoints(const std::vector<Eigen::Vector3d>& points)
{
  this->Points = points;
  this->UpdatePoints();
}

void SliceView::SetSurface(vtkPolyData* surface)
{
  if (this->OutlineActor)
  {
    this->Renderer->RemoveActor(this->OutlineActor);
    this->OutlineActor = nullptr;
  }
  this->Outline = nullptr;
  if (!surface)
  {
    return;
  }
  this->Outline = vtkSmartPointer<vtkLumenSliceOutline>::New();
  this->Outline->SetSurface(surface, this->Axis);
  this->Outline->SetPosition(this->Position);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(this->Outline->GetOutputPort());
  this->OutlineActor = LineActor(mapper, this->LineOffset * this->Normal, 1.0, 0.55, 0.2, 2.0);
  this->Renderer->AddActor(this->OutlineActor);
}

vtkPolyData* SliceView::GetSurfaceOutline() const
{
  if (!this->Outline)
  {
    return nullptr;
  }
  this->Outline->Update();
  return this->Outline->GetOutput();
}

void SliceView::SetOverlay(vtkImageData* image, double opacity)
{
  if (!(opacity >= 0.0 && opacity <= 1.0))
  {
    throw ParameterError("opacity", "must be in [0, 1], got " + FormatNumber(opacity));
  }
  if (this->OverlaySlice)
  {
    this->Renderer->RemoveViewProp(this->OverlaySlice);
    this->OverlaySlice = nullptr;
  }
  this->Overlay.reset();
  if (!image)
  {
    return;
  }
  if (!image->GetPointData()->GetScalars() || image->GetNumberOfPoints() == 0)
  {
    throw Error("slice overlay: the image is empty");
  }
  this->Overlay = std::make_unique<Resampler>(image, *this);
  double range[2] = { image->GetScalarRange()[0], image->GetScalarRange()[1] };
  if (range[0] >= 0.0 && range[1] <= 1.0)
  {
    range[0] = 0.0;
    range[1] = 1.0;
  }
  // Hot, red to yellow, transparent at the low end so only what stands out shows (a mask's
  // inside is yellow, its outside clear).
  vtkNew<vtkLookupTable> table;
  table->SetNumberOfTableValues(256);
  table->SetTableRange(range[0], std::max(range[1], range[0] + 1e-6));
  for (int i = 0; i < 256; ++i)
  {
    const double t = i / 255.0;
    table->SetTableValue(
      i, std::min(1.0, 2.0 * t), std::clamp(2.0 * t - 1.0, 0.0, 1.0), 0.0, std::min(1.0, 4.0 * t));
  }
  table->Build();
  vtkNew<vtkImageSliceMapper> mapper;
  mapper->SetInputConnection(this->Overlay->Reslice->GetOutputPort());
  mapper->BorderOn();
  this->OverlaySlice = vtkSmartPointer<vtkImageSlice>::New();
  this->OverlaySlice->SetMapper(mapper);
  this->OverlaySlice->GetProperty()->SetLookupTable(table);
  this->OverlaySlice->GetProperty()->UseLookupTableScalarRangeOn();
  this->OverlaySlice->GetProperty()->SetOpacity(opacity);
  this->OverlaySlice->GetProperty()->SetInterpolationTypeToLinear();
  this->OverlaySlice->PickableOff();
  this->Renderer->AddViewProp(this->OverlaySlice);
  this->UpdatePlane();
}

vtkImageData* SliceView::GetSliceImage() const
{
  this->Image->Reslice->Update();
  return this->Image->Reslice->GetOutput();
}

vtkImageData* SliceView::GetOverlayImage() const
{
  if (!this->Overlay)
  {
    return nullptr;
  }
  this->Overlay->Reslice->Update();
  return this->Overlay->Reslice->GetOutput();
}

void SliceView::SetMarkerSize(double mm)
{
  if (!(mm > 0.0) || !std::isfinite(mm))
  {
    throw ParameterError("marker_size", "must be a finite number > 0 mm");
  }
  this->MarkerSize = mm;
  this->UpdatePoints();
}

void SliceView::SetCameraLineLength(double mm)
{
  if (!(mm > 0.0) || !std::isfinite(mm))
  {
    throw ParameterError("camera_line_length", "must be a finite number > 0 mm");
  }
  this->CameraLineLength = mm;
  this->UpdateCrosshair();
}

void SliceView::SetCrosshairGap(double mm)
{
  if (!(mm >= 0.0) || !std::isfinite(mm))
  {
    throw ParameterError("crosshair_gap", "must be a finite number >= 0 mm");
  }
  this->CrosshairGap = mm;
  this->UpdateCrosshair();
}

} // namespace rendering
} // namespace lumen
