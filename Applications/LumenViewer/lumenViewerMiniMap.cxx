#include "lumenViewerMiniMap.h"

#include "lumenError.h"
#include "lumenLog.h"

#include <QVBoxLayout>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>

#include <vtkActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleUser.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

namespace lumen
{
namespace viewer
{

MiniMapView::MiniMapView(QWidget* parent)
  : QWidget(parent)
{
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  this->Widget = new QVTKOpenGLStereoWidget(this);
  this->Widget->setObjectName("minimap");
  this->Widget->embeddedOpenGLWindow()->setObjectName("minimap-window");
  this->Widget->setMinimumSize(160, 120);
  this->Window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  this->Window->SetMultiSamples(0);
  this->Widget->setRenderWindow(this->Window);
  this->Window->AddRenderer(this->Map);
  this->Map->SetBackground(0.08, 0.08, 0.1);
  this->Map->InteractiveOff();
  this->Over->InteractiveOff();
  vtkNew<vtkInteractorStyleUser> still; // a map to look at, not to turn
  this->Window->GetInteractor()->SetInteractorStyle(still);
  this->Marker = std::make_unique<rendering::CameraMarker>(14.0);
  layout->addWidget(this->Widget);
  new PresentationBooking(this->Widget->embeddedOpenGLWindow(), this->Redraws.GetBudget());
  // The map drawn into a picture once its size has settled (a resize draws it again).
  this->PictureTimer.setObjectName("minimap-timer");
  this->PictureTimer.setSingleShot(true);
  this->PictureTimer.setInterval(200);
  connect(&this->PictureTimer, &QTimer::timeout, this, &MiniMapView::MakePicture);
}

MiniMapView::~MiniMapView() = default;

vtkRenderWindow* MiniMapView::GetRenderWindow() const
{
  return this->Window;
}

void MiniMapView::SetViews(std::shared_ptr<ViewBundle> views)
{
  this->Views = std::move(views);
  this->Pose.reset(); // a new run: no marker until the endoscope flies in it
  this->Marker->GetActor()->VisibilityOff();
  this->FromPicture = false;
  this->PictureSize = { 0, 0 };
  this->Over->RemoveAllViewProps();
  if (this->Window->HasRenderer(this->Over))
  {
    this->Window->RemoveRenderer(this->Over);
  }
  if (this->Views && this->Views->Scene)
  {
    // Drawn live until the picture is made.
    rendering::ShowMiniMap(*this->Views->Scene, this->Map);
    this->Map->AddActor(this->Marker->GetActor());
    this->PictureTimer.start();
  }
  else
  {
    this->Map->RemoveAllViewProps();
  }
  this->MarkDirty();
}

void MiniMapView::SetPose(const rendering::CameraPose& pose)
{
  this->Pose = pose;
  this->Marker->GetActor()->VisibilityOn();
  this->MarkDirty();
}

void MiniMapView::Render()
{
  this->Dirty = false;
  if (this->Pose)
  {
    this->Marker->SetPose(*this->Pose);
  }
  this->Window->Render();
  const int* size = this->Map->GetSize();
  if (this->Views && this->Views->Scene && !this->PictureTimer.isActive() &&
    (size[0] != this->PictureSize[0] || size[1] != this->PictureSize[1]))
  {
    this->PictureTimer.start();
  }
}

void MiniMapView::MarkDirty()
{
  this->Dirty = true;
  this->Redraws.Request();
}

bool MiniMapView::RedrawNext(TimeBudget& budget)
{
  if (!this->Dirty || !this->Widget->isVisible())
  {
    return false; // an unseen map is drawn when it shows (resizeEvent)
  }
  budget.Run(
    [this]
    {
      this->Render();
      this->Window->WaitForCompletion(); // the budget counts the drawing, too
    });
  return false;
}

void MiniMapView::resizeEvent(QResizeEvent* event)
{
  QWidget::resizeEvent(event);
  this->MarkDirty(); // the redraw finds the new size and has the picture made again
}

void MiniMapView::MakePicture()
{
  if (!this->Views || !this->Views->Scene || !this->Widget->isVisible())
  {
    return;
  }
  const int* size = this->Map->GetSize();
  if (size[0] < 1 || size[1] < 1 ||
    (this->FromPicture && size[0] == this->PictureSize[0] && size[1] == this->PictureSize[1]))
  {
    return;
  }
  try
  {
    const auto picture = rendering::RenderMiniMapPicture(*this->Views->Scene, size[0], size[1]);
    rendering::ShowMiniMapPicture(*this->Views->Scene, this->Map, picture, this->Over);
    this->Over->AddActor(this->Marker->GetActor());
    this->FromPicture = true;
    this->PictureSize = { size[0], size[1] };
    this->MarkDirty();
  }
  catch (const Error& e)
  {
    // The live map stays: it looks the same and only costs more per redraw.
    log::Warning(std::string("mini-map drawn live: ") + e.what());
  }
}

} // namespace viewer
} // namespace lumen
