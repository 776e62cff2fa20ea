#include "lumenViewerView3D.h"

#include "lumenLog.h"
#include "lumenUnfoldedDisplay.h"
#include "vtkLumenEndoscopeStyle.h"
#include "vtkLumenTrackballStyle.h"

#include <QMetaObject>
#include <QVBoxLayout>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkInteractorStyleUser.h>
#include <vtkLineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTextureMapToCylinder.h>
#include <vtkTriangleFilter.h>
#include <vtkTubeFilter.h>

namespace lumen
{
namespace viewer
{

using rendering::CameraPose;
using rendering::View;

const char* ViewModeName(ViewMode mode)
{
  switch (mode)
  {
    case ViewMode::Model:
      return "model";
    case ViewMode::External:
      return "external";
    case ViewMode::FlyThrough:
      return "fly-through";
    case ViewMode::WalkThrough:
      return "walk-through";
    case ViewMode::Unfolded:
      return "unfolded";
  }
  return "?";
}

namespace
{

CameraPose FromViewPose(const rendering::ViewPose& pose)
{
  vtkNew<vtkCamera> camera;
  camera->SetPosition(pose.Position.data());
  camera->SetFocalPoint(pose.FocalPoint.data());
  camera->SetViewUp(pose.ViewUp.data());
  return rendering::PoseFromCamera(camera);
}

} // namespace

View3D::View3D(QWidget* parent)
  : QWidget(parent)
{
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  this->Widget = new QVTKOpenGLStereoWidget(this);
  this->Widget->setObjectName("view3d");
  this->Widget->embeddedOpenGLWindow()->setObjectName("view3d-window");
  this->Widget->setMinimumSize(320, 240);
  this->Window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  this->Window->SetMultiSamples(0);
  this->Widget->setRenderWindow(this->Window);
  this->Window->AddRenderer(this->Renderer);
  this->Renderer->SetBackground(0.12, 0.12, 0.16);
  layout->addWidget(this->Widget);

  this->Trackball = vtkSmartPointer<vtkLumenTrackballStyle>::New();
  this->Endoscope = vtkSmartPointer<vtkLumenEndoscopeStyle>::New();
  // The scene's endoscope planes (Scene::PlaceEndoscope, as the offscreen frames have them), not
  // the visible props' bounds asked of every chunk at every move.
  this->Endoscope->AutoClippingRangeOff();
  this->Still = vtkSmartPointer<vtkInteractorStyleUser>::New();
  this->Window->GetInteractor()->SetInteractorStyle(this->Trackball);
  this->Marker = std::make_unique<rendering::CameraMarker>(8.0);

  // Before each frame: the endoscope's pose follows the camera. After it: the frame rate,
  // the coverage and the linked views (queued, so they never draw inside this frame).
  vtkNew<vtkCallbackCommand> start;
  start->SetClientData(this);
  start->SetCallback(
    [](vtkObject*, unsigned long, void* self, void*)
    {
      auto* view = static_cast<View3D*>(self);
      if (view->Mode == ViewMode::FlyThrough || view->Mode == ViewMode::WalkThrough)
      {
        view->Pose = rendering::PoseFromCamera(view->Renderer->GetActiveCamera());
        view->HavePose = true;
      }
    });
  this->Window->AddObserver(vtkCommand::StartEvent, start);
  vtkNew<vtkCallbackCommand> end;
  end->SetClientData(this);
  end->SetCallback([](vtkObject*, unsigned long, void* self, void*)
    { static_cast<View3D*>(self)->AfterRender(); });
  this->Window->AddObserver(vtkCommand::EndEvent, end);
  vtkNew<vtkCallbackCommand> collided;
  collided->SetClientData(this);
  collided->SetCallback([](vtkObject*, unsigned long, void* self, void*)
    { emit static_cast<View3D*>(self)->Collided(); });
  this->Endoscope->AddObserver(vtkLumenEndoscopeStyle::CollisionEvent, collided);
  vtkNew<vtkCallbackCommand> click;
  click->SetClientData(this);
  click->SetCallback([](vtkObject*, unsigned long, void* self, void*)
    { static_cast<View3D*>(self)->OnUnfoldedClick(); });
  this->Still->AddObserver(vtkCommand::LeftButtonPressEvent, click);

  this->PlayTimer.setObjectName("play-timer");
  this->PlayTimer.setInterval(15);
  connect(&this->PlayTimer, &QTimer::timeout, this,
    [this]
    {
      const double seconds = this->PlayClock.restart() / 1000.0;
      this->Step(std::min(seconds, 0.2));
    });
  this->FrameClock.start();
  // The last pose of a flight is counted too, when the budget allows.
  this->CoverageTimer.setObjectName("coverage-timer");
  this->CoverageTimer.setSingleShot(true);
  connect(&this->CoverageTimer, &QTimer::timeout, this,
    [this] { this->CoverageBudget.Run([this] { this->UpdateCoverage(); }); });
}

View3D::~View3D() = default;

namespace
{
/// A closed tube 40 mm long, radius 5, along x, with texture coordinates, and its axis as a
/// walk-through path: the smallest organ every view can draw.
ViewBundle TinyOrgan()
{
  vtkNew<vtkLineSource> axis;
  axis->SetPoint1(0.0, 0.0, 0.0);
  axis->SetPoint2(40.0, 0.0, 0.0);
  axis->SetResolution(8);
  vtkNew<vtkTubeFilter> tube;
  tube->SetInputConnection(axis->GetOutputPort());
  tube->SetRadius(5.0);
  tube->SetNumberOfSides(16);
  tube->CappingOn();
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(tube->GetOutputPort());
  vtkNew<vtkTextureMapToCylinder> tcoords;
  tcoords->SetInputConnection(triangles->GetOutputPort());
  tcoords->Update();
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> tangent, normal, arc;
  tangent->SetName("Tangent");
  tangent->SetNumberOfComponents(3);
  normal->SetName("Normals");
  normal->SetNumberOfComponents(3);
  arc->SetName("ArcLength");
  vtkNew<vtkCellArray> line;
  line->InsertNextCell(9);
  for (int i = 0; i < 9; ++i)
  {
    points->InsertNextPoint(4.0 + 4.0 * i, 0.0, 0.0);
    tangent->InsertNextTuple3(1.0, 0.0, 0.0);
    normal->InsertNextTuple3(0.0, 0.0, 1.0);
    arc->InsertNextValue(4.0 * i);
    line->InsertCellPoint(i);
  }
  auto path = vtkSmartPointer<vtkPolyData>::New();
  path->SetPoints(points);
  path->SetLines(line);
  path->GetPointData()->AddArray(tangent);
  path->GetPointData()->SetNormals(normal);
  path->GetPointData()->AddArray(arc);
  auto texture = vtkSmartPointer<vtkImageData>::New();
  texture->SetDimensions(8, 8, 1);
  texture->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  texture->GetPointData()->GetScalars()->Fill(200);
  pipeline::RunResult result;
  result.Surface.Mesh = tcoords->GetPolyDataOutput();
  result.Surface.Quality = surface::AnalyzeSurface(result.Surface.Mesh);
  result.Path.Path = path;
  texture::TextureStageResult t;
  t.Mesh = tcoords->GetPolyDataOutput();
  result.Texture = t;
  result.TextureImage = texture;
  return BuildViews(result, nullptr, {});
}
} // namespace

void View3D::showEvent(QShowEvent* event)
{
  QWidget::showEvent(event);
  if (!this->WarmedUp)
  {
    this->WarmedUp = true;
    QTimer::singleShot(0, this, &View3D::WarmUp);
  }
}

void View3D::WarmUp()
{
  if (this->Views)
  {
    return; // an organ came first
  }
  try
  {
    this->SetViews(std::make_shared<ViewBundle>(TinyOrgan()));
    for (ViewMode mode : { ViewMode::Model, ViewMode::External, ViewMode::FlyThrough,
           ViewMode::WalkThrough, ViewMode::Unfolded })
    {
      this->SetMode(mode);
      this->Render();
    }
  }
  catch (const std::exception& e)
  {
    log::Debug(std::string("the 3D view's warm-up failed: ") + e.what());
  }
  this->Mode = ViewMode::Model;
  this->SetViews(nullptr);
  this->FrameTimes.clear();
}

vtkRenderWindow* View3D::GetRenderWindow() const
{
  return this->Window;
}

vtkLumenEndoscopeStyle* View3D::GetEndoscopeStyle() const
{
  return this->Endoscope;
}

const rendering::WallCollision* View3D::GetCollision() const
{
  return this->Views ? this->Views->Collision.get() : nullptr;
}

void View3D::SetViews(std::shared_ptr<ViewBundle> views)
{
  const double arc = this->GetArcLength();
  this->Pause();
  this->Views = std::move(views);
  this->Walk.reset();
  this->HavePose = false;
  if (this->Views && this->Views->Scene && this->Views->Scene->HasPath())
  {
    this->Walk = std::make_unique<rendering::WalkThrough>(this->Views->Scene->GetPath());
    this->Walk->SetArcLength(arc);
    try
    {
      this->Walk->SetKeyframes(this->Keyframes);
    }
    catch (const Error& e)
    {
      log::Warning(std::string("keyframes not used with this path: ") + e.what());
      this->Keyframes.clear();
    }
  }
  this->Endoscope->SetCollision(this->Views ? this->Views->Collision : nullptr);
  if (this->Views && this->Views->Scene)
  {
    this->Views->Scene->ShowSeen(nullptr);
  }
  if (!this->Walk &&
    (this->Mode == ViewMode::WalkThrough || this->Mode == ViewMode::Unfolded ||
      this->Mode == ViewMode::FlyThrough))
  {
    this->Mode = ViewMode::Model;
  }
  this->ShowMode();
  emit this->CoverageChanged(this->GetCoverage());
  emit this->ViewsChanged();
}

bool View3D::SetMode(ViewMode mode)
{
  if (!this->HasScene())
  {
    return false;
  }
  const bool needsPath = mode == ViewMode::WalkThrough || mode == ViewMode::Unfolded ||
    (mode == ViewMode::FlyThrough && !this->HavePose);
  if (needsPath && !this->Walk)
  {
    return false;
  }
  if (mode == ViewMode::Unfolded && !this->Views->Unfolded)
  {
    return false;
  }
  if (mode != ViewMode::WalkThrough)
  {
    this->Pause();
  }
  this->Mode = mode;
  this->ShowMode();
  emit this->ModeChanged(static_cast<int>(mode));
  return true;
}

void View3D::ShowMode()
{
  vtkRenderWindowInteractor* interactor = this->Window->GetInteractor();
  if (!this->HasScene())
  {
    this->Renderer->RemoveAllViewProps();
    this->RequestRender();
    return;
  }
  rendering::Scene& scene = *this->Views->Scene;
  const double arc = this->GetArcLength();
  switch (this->Mode)
  {
    case ViewMode::Model:
      scene.Show(View::Model, this->Renderer);
      interactor->SetInteractorStyle(this->Trackball);
      break;
    case ViewMode::External:
      scene.ShowSeen(
        this->ShowSeen && this->Views->Coverage ? &this->Views->Coverage->GetSeen() : nullptr);
      scene.Show(View::External, this->Renderer);
      if (this->HavePose)
      {
        this->Marker->SetPose(this->Pose);
        this->Renderer->AddActor(this->Marker->GetActor());
      }
      interactor->SetInteractorStyle(this->Trackball);
      break;
    case ViewMode::FlyThrough:
      scene.ShowInside(this->Renderer, this->HavePose ? this->Pose : this->Walk->GetPose());
      // The endoscope's own lamp at the tip replaces the scene's.
      this->Renderer->RemoveAllLights();
      this->Endoscope->ApplyView(this->Renderer);
      interactor->SetInteractorStyle(this->Endoscope);
      break;
    case ViewMode::WalkThrough:
      scene.Show(View::Walk, this->Renderer, arc);
      this->PlaceWalkCamera();
      interactor->SetInteractorStyle(this->Still);
      break;
    case ViewMode::Unfolded:
      this->ShowUnfolded();
      interactor->SetInteractorStyle(this->Still);
      break;
  }
  this->RequestRender();
}

void View3D::ShowUnfolded()
{
  const rendering::UnfoldedView& unfolded = *this->Views->Unfolded;
  vtkSmartPointer<vtkImageData> image = unfolded.Image;
  if (this->ShowSeen && this->Views->Coverage)
  {
    image = rendering::TintUnseen(unfolded, this->Views->Coverage->GetSeen());
  }
  this->UnfoldedActor = rendering::ShowUnfoldedImage(image, this->Renderer);
}

void View3D::OnUnfoldedClick()
{
  if (this->Mode != ViewMode::Unfolded || !this->Views || !this->Views->Unfolded)
  {
    return;
  }
  const int* position = this->Window->GetInteractor()->GetEventPosition();
  int column = 0, row = 0;
  rendering::ViewPose pose;
  if (rendering::PickTexel(
        *this->Views->Unfolded, this->Renderer, position[0], position[1], column, row) &&
    rendering::TexelPose(*this->Views->Unfolded, column, row, pose))
  {
    // Queued: the style's event must return before the view changes under it.
    const CameraPose target = FromViewPose(pose);
    QMetaObject::invokeMethod(
      this, [this, target] { this->FlyTo(target); }, Qt::QueuedConnection);
  }
}

void View3D::PlaceWalkCamera()
{
  if (this->Walk && this->HasScene())
  {
    this->Views->Scene->PlaceEndoscope(this->Renderer, this->Walk->GetPose());
  }
}

void View3D::Render()
{
  this->RenderRequested = false;
  this->Window->Render();
}

void View3D::RequestRender()
{
  if (!this->RenderRequested)
  {
    this->RenderRequested = true;
    QTimer::singleShot(0, this,
      [this]
      {
        if (this->RenderRequested)
        {
          this->Render();
        }
      });
  }
}

void View3D::AfterRender()
{
  const qint64 now = this->FrameClock.elapsed();
  this->FrameTimes.push_back(now);
  while (!this->FrameTimes.empty() && this->FrameTimes.front() < now - 1000)
  {
    this->FrameTimes.erase(this->FrameTimes.begin());
  }
  if (this->Mode != ViewMode::FlyThrough && this->Mode != ViewMode::WalkThrough)
  {
    return;
  }
  QMetaObject::invokeMethod(
    this,
    [this]
    {
      this->ScheduleCoverage();
      emit this->PoseChanged();
    },
    Qt::QueuedConnection);
}

double View3D::GetFramesPerSecond() const
{
  if (this->FrameTimes.size() < 2)
  {
    return 0.0;
  }
  const double span = static_cast<double>(this->FrameTimes.back() - this->FrameTimes.front());
  return span > 0 ? 1000.0 * static_cast<double>(this->FrameTimes.size() - 1) / span : 0.0;
}

void View3D::Play()
{
  if (!this->Walk)
  {
    return;
  }
  if (this->Mode != ViewMode::WalkThrough)
  {
    this->SetMode(ViewMode::WalkThrough);
  }
  if (this->Walk->GetArcLength() >= this->Walk->GetLength() && !this->Walk->GetReverse())
  {
    this->Walk->SetArcLength(0.0);
  }
  this->Walk->Play();
  this->PlayClock.restart();
  this->PlayTimer.start();
  emit this->PlayingChanged(true);
}

void View3D::Pause()
{
  if (this->Walk)
  {
    this->Walk->Pause();
  }
  if (this->PlayTimer.isActive())
  {
    this->PlayTimer.stop();
    emit this->PlayingChanged(false);
  }
}

bool View3D::IsPlaying() const
{
  return this->Walk && this->Walk->IsPlaying();
}

void View3D::SetSpeed(double mmPerSecond)
{
  if (this->Walk)
  {
    this->Walk->SetSpeed(mmPerSecond);
  }
}

void View3D::SetReverse(bool reverse)
{
  if (this->Walk)
  {
    this->Walk->SetReverse(reverse);
    if (this->Mode == ViewMode::WalkThrough)
    {
      this->PlaceWalkCamera();
      this->Render();
    }
  }
}

void View3D::ScrubTo(double arcLength)
{
  if (!this->Walk)
  {
    return;
  }
  this->Walk->SetArcLength(arcLength);
  if (this->Mode == ViewMode::WalkThrough)
  {
    this->ShowMode();
  }
  else
  {
    this->SetMode(ViewMode::WalkThrough);
  }
}

void View3D::Step(double seconds)
{
  if (!this->Walk)
  {
    return;
  }
  this->Walk->Advance(seconds);
  if (this->Mode == ViewMode::WalkThrough)
  {
    this->Views->Scene->Show(View::Walk, this->Renderer, this->Walk->GetArcLength());
    // While it plays, the light frames of a moving camera; paused, the full picture.
    this->Views->Scene->SetMoving(this->Renderer, this->Walk->IsPlaying());
    this->PlaceWalkCamera();
    this->Render();
  }
  if (!this->Walk->IsPlaying())
  {
    this->Pause();
  }
}

double View3D::GetArcLength() const
{
  return this->Walk ? this->Walk->GetArcLength() : 0.0;
}

double View3D::GetPathLength() const
{
  return this->Walk ? this->Walk->GetLength() : 0.0;
}

void View3D::SetKeyframes(const std::vector<rendering::Keyframe>& keyframes)
{
  if (this->Walk)
  {
    this->Walk->SetKeyframes(keyframes); // throws ParameterError naming the keyframe
  }
  this->Keyframes = keyframes;
  if (this->Mode == ViewMode::WalkThrough)
  {
    this->PlaceWalkCamera();
    this->Render();
  }
}

const std::vector<rendering::Keyframe>& View3D::GetKeyframes() const
{
  return this->Keyframes;
}

CameraPose View3D::GetEndoscopePose() const
{
  if (this->HavePose)
  {
    return this->Pose;
  }
  return this->Walk ? this->Walk->GetPose() : CameraPose();
}

void View3D::FlyTo(const CameraPose& pose)
{
  this->Pose = pose;
  this->HavePose = true;
  if (this->Mode == ViewMode::FlyThrough)
  {
    this->Views->Scene->PlaceEndoscope(this->Renderer, pose);
    this->Endoscope->ApplyView(this->Renderer);
    this->Render();
  }
  else
  {
    this->SetMode(ViewMode::FlyThrough);
  }
  emit this->PoseChanged();
}

bool View3D::FlyToPoint(const Eigen::Vector3d& point)
{
  const rendering::WallCollision* collision = this->GetCollision();
  if (!collision || !collision->IsInside(point, collision->RequiredClearance(point)))
  {
    return false;
  }
  CameraPose pose = this->GetEndoscopePose();
  pose.Position = point;
  this->FlyTo(pose);
  return true;
}

void View3D::SetShowSeen(bool show)
{
  this->ShowSeen = show;
  if (this->Mode == ViewMode::External || this->Mode == ViewMode::Unfolded)
  {
    this->ShowMode();
  }
}

double View3D::GetCoverage() const
{
  if (!this->Views || !this->Views->Coverage)
  {
    return -1.0;
  }
  return this->Views->Coverage->GetFigures().AreaFraction();
}

void View3D::ScheduleCoverage()
{
  if (this->CoverageTimer.isActive())
  {
    return; // the timer takes the pose the camera has when it fires
  }
  if (this->CoverageBudget.Due())
  {
    this->CoverageBudget.Run([this] { this->UpdateCoverage(); });
  }
  else
  {
    this->CoverageTimer.start(this->CoverageBudget.Wait());
  }
}

void View3D::UpdateCoverage()
{
  if (!this->Views || !this->Views->Coverage || !this->HavePose)
  {
    return;
  }
  if (this->Views->Coverage->Update(rendering::ToViewPose(this->Pose)) > 0)
  {
    emit this->CoverageChanged(this->GetCoverage());
  }
}

void View3D::ResetCoverage()
{
  if (this->Views && this->Views->Coverage)
  {
    this->Views->Coverage->Reset();
    emit this->CoverageChanged(this->GetCoverage());
  }
}

bool View3D::NextUnseen()
{
  if (!this->Views || !this->Views->Coverage || !this->Walk)
  {
    return false;
  }
  rendering::Coverage& coverage = *this->Views->Coverage;
  for (const rendering::UnseenPatch& patch : rendering::FindUnseenPatches(coverage, 1.0))
  {
    rendering::ViewPose pose;
    if (rendering::PoseForPatch(coverage, patch, this->Views->Scene->GetPath(), pose))
    {
      this->FlyTo(FromViewPose(pose));
      this->UpdateCoverage();
      return true;
    }
  }
  return false;
}

} // namespace viewer
} // namespace lumen
