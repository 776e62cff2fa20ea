#include "lumenViewerSlices.h"

#include "lumenError.h"
#include "lumenLog.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>

#include <vtkCallbackCommand.h>
#include <vtkDataArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkInteractorStyleUser.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>

namespace lumen
{
namespace viewer
{

using rendering::SliceOrientation;

namespace
{
constexpr SliceOrientation Orientations[3] = { SliceOrientation::Axial, SliceOrientation::Coronal,
  SliceOrientation::Sagittal };
constexpr const char* Names[3] = { "axial", "coronal", "sagittal" };

struct ClickData
{
  SlicePanel* Panel;
  int Index;
};
} // namespace

SlicePanel::SlicePanel(QWidget* parent)
  : QWidget(parent)
{
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel("Window"));
  this->WindowLevel = new QComboBox;
  this->WindowLevel->setObjectName("window_level");
  for (const std::string& name : rendering::WindowLevelPresetNames())
  {
    this->WindowLevel->addItem(QString::fromStdString(name));
  }
  this->WindowLevel->setCurrentText("soft-tissue");
  connect(this->WindowLevel, &QComboBox::currentTextChanged, this,
    [this](const QString& name) { this->SetWindowLevel(name.toStdString()); });
  top->addWidget(this->WindowLevel, 1);
  layout->addLayout(top);
  for (int i = 0; i < 3; ++i)
  {
    auto* widget = new QVTKOpenGLStereoWidget(this);
    widget->setObjectName(QString("slice-") + Names[i]);
    widget->embeddedOpenGLWindow()->setObjectName(QString("slice-") + Names[i] + "-window");
    widget->setMinimumSize(160, 160);
    this->Windows[i] = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    this->Windows[i]->SetMultiSamples(0);
    widget->setRenderWindow(this->Windows[i]);
    vtkNew<vtkInteractorStyleUser> still;
    this->Windows[i]->GetInteractor()->SetInteractorStyle(still);
    vtkNew<vtkCallbackCommand> click;
    click->SetClientData(new ClickData{ this, i });
    click->SetClientDataDeleteCallback([](void* data) { delete static_cast<ClickData*>(data); });
    click->SetCallback(
      [](vtkObject*, unsigned long, void* data, void*)
      {
        auto* d = static_cast<ClickData*>(data);
        d->Panel->Click(d->Index);
      });
    still->AddObserver(vtkCommand::LeftButtonPressEvent, click);
    new PresentationBooking(widget->embeddedOpenGLWindow(), this->Redraws.GetBudget());
    this->Widgets[i] = widget;
    layout->addWidget(widget, 1);
  }
  // One slice per tick, in turn, within the time budget (Redraws): while the camera flies the
  // slices follow it without eating the 3D view's frames.
}

void SlicePanel::MarkDirty()
{
  this->Dirty = true;
  this->Redraws.Request();
}

bool SlicePanel::RedrawNext(TimeBudget& budget)
{
  if (this->Dirty)
  {
    this->Stale = { true, true, true };
    this->Dirty = false;
  }
  for (int k = 0; k < 3; ++k)
  {
    const int i = (this->Next + k) % 3;
    if (this->Stale[i])
    {
      this->Stale[i] = false;
      this->Next = (i + 1) % 3;
      if (this->Widgets[i]->isVisible())
      {
        budget.Run(
          [this, i]
          {
            this->Draw(i);
            this->Windows[i]->WaitForCompletion(); // the budget counts the drawing, too
          });
      }
      break;
    }
  }
  return this->Stale[0] || this->Stale[1] || this->Stale[2];
}

SlicePanel::~SlicePanel() = default;

void SlicePanel::showEvent(QShowEvent* event)
{
  QWidget::showEvent(event);
  if (!this->WarmedUp)
  {
    this->WarmedUp = true;
    QTimer::singleShot(0, this, &SlicePanel::WarmUp);
  }
}

void SlicePanel::WarmUp()
{
  if (this->Set)
  {
    return; // a volume came first
  }
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(4, 4, 4);
  volume->AllocateScalars(VTK_SHORT, 1);
  volume->GetPointData()->GetScalars()->Fill(-1000);
  this->SetSlices(BuildSlices(volume, nullptr));
  this->SetSeeds({ { Eigen::Vector3d(1.5, 1.5, 1.5), 1.0 } });
  this->Render();
  this->SetSeeds({});
  this->SetSlices(nullptr);
}

void SlicePanel::SetSlices(std::shared_ptr<SliceSet> slices)
{
  const bool newVolume = !slices || !this->Set || slices->Volume != this->Set->Volume;
  for (int i = 0; i < 3; ++i)
  {
    this->Windows[i]->GetRenderers()->RemoveAllItems();
  }
  this->Set = std::move(slices);
  if (newVolume)
  {
    this->Pose.reset();
    this->Overlay = nullptr;
  }
  if (!this->HasVolume())
  {
    this->Render();
    return;
  }
  vtkImageData* volume = this->Set->Volume;
  for (int i = 0; i < 3; ++i)
  {
    this->Windows[i]->AddRenderer(this->Set->Views[i]->GetRenderer());
  }
  const bool colour =
    volume->GetNumberOfScalarComponents() > 1 || volume->GetScalarType() == VTK_UNSIGNED_CHAR;
  this->WindowLevel->setEnabled(!colour);
  this->SetWindowLevel(colour ? "auto" : this->WindowLevel->currentText().toStdString());
  for (auto& view : this->Set->Views)
  {
    view->SetSeeds(this->Seeds);
    view->SetPoints(this->Points);
    if (this->Overlay)
    {
      view->SetOverlay(this->Overlay);
    }
  }
  if (!this->Pose)
  {
    double centre[3];
    volume->GetCenter(centre);
    rendering::CameraPose pose;
    pose.Position = Eigen::Vector3d(centre[0], centre[1], centre[2]);
    this->Pose = pose;
  }
  this->MarkDirty(); // moved to the pose and drawn by the next ticks
}

void SlicePanel::SetOverlay(vtkImageData* image)
{
  this->Overlay = image;
  if (this->Set)
  {
    for (auto& view : this->Set->Views)
    {
      view->SetOverlay(image);
    }
  }
  this->MarkDirty();
}

void SlicePanel::SetSeeds(const std::vector<std::pair<Eigen::Vector3d, double>>& seeds)
{
  this->Seeds = seeds;
  if (this->Set)
  {
    for (auto& view : this->Set->Views)
    {
      view->SetSeeds(seeds);
    }
  }
  this->MarkDirty();
}

void SlicePanel::SetPoints(const std::vector<Eigen::Vector3d>& points)
{
  this->Points = points;
  if (this->Set)
  {
    for (auto& view : this->Set->Views)
    {
      view->SetPoints(points);
    }
  }
  this->MarkDirty();
}

void SlicePanel::SetCameraPose(const rendering::CameraPose& pose)
{
  this->Pose = pose;
  this->MarkDirty();
}

void SlicePanel::Draw(int i)
{
  if (this->Pose && this->HasVolume())
  {
    this->Set->Views[static_cast<size_t>(i)]->SetCameraPose(*this->Pose);
  }
  this->Windows[i]->Render();
}

void SlicePanel::SetWindowLevel(const std::string& preset)
{
  if (!this->HasVolume())
  {
    return;
  }
  const rendering::WindowLevel wl = rendering::WindowLevelPreset(preset, this->Set->Volume);
  for (auto& view : this->Set->Views)
  {
    view->SetWindowLevel(wl);
  }
  this->MarkDirty();
}

rendering::SliceView* SlicePanel::GetSliceView(SliceOrientation orientation) const
{
  if (!this->HasVolume())
  {
    return nullptr;
  }
  for (size_t i = 0; i < this->Set->Views.size(); ++i)
  {
    if (Orientations[i] == orientation)
    {
      return this->Set->Views[i].get();
    }
  }
  return nullptr;
}

QVTKOpenGLStereoWidget* SlicePanel::GetWidget(SliceOrientation orientation) const
{
  return this->Widgets[static_cast<size_t>(orientation)];
}

void SlicePanel::Render()
{
  this->Dirty = false;
  this->Stale = { false, false, false };
  for (int i = 0; i < 3; ++i)
  {
    if (this->Widgets[i]->isVisible())
    {
      this->Draw(i);
    }
  }
}

void SlicePanel::Click(int index)
{
  if (!this->HasVolume())
  {
    return;
  }
  const int* position = this->Windows[index]->GetInteractor()->GetEventPosition();
  const std::optional<Eigen::Vector3d> point =
    this->Set->Views[static_cast<size_t>(index)]->Pick(position[0], position[1]);
  if (point)
  {
    const Eigen::Vector3d p = *point;
    QMetaObject::invokeMethod(
      this, [this, p] { emit this->PointClicked(p.x(), p.y(), p.z()); }, Qt::QueuedConnection);
  }
}

} // namespace viewer
} // namespace lumen
