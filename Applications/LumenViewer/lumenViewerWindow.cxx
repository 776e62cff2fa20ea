#include "lumenViewerWindow.h"

#include "lumenCameraReadout.h"
#include "lumenLog.h"
#include "lumenViewerBookmarks.h"
#include "lumenViewerMiniMap.h"
#include "lumenViewerPanel.h"
#include "lumenViewerRunner.h"
#include "lumenViewerSlices.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QFileDialog>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QToolBar>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>

namespace lumen
{
namespace viewer
{

MainWindow::MainWindow(QWidget* parent)
  : QMainWindow(parent)
{
  this->setWindowTitle("Lumen Viewer");
  this->setAcceptDrops(true);
  this->Worker = new Runner(this);
  auto* split = new QSplitter(Qt::Horizontal, this);
  this->View = new View3D(split);
  // The linked views beside the 3D view: the mini-map over the slices.
  auto* linked = new QSplitter(Qt::Vertical, split);
  this->MiniMap = new MiniMapView(linked);
  this->Slices = new SlicePanel(linked);
  linked->addWidget(this->MiniMap);
  linked->addWidget(this->Slices);
  linked->setStretchFactor(0, 1);
  linked->setStretchFactor(1, 3);
  split->addWidget(this->View);
  split->addWidget(linked);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  split->setSizes({ 900, 330 });
  this->setCentralWidget(split);
  this->BuildDocks();
  this->BuildActions();
  this->BuildToolBar();
  this->BuildStatusBar();
  this->ConnectRunner();
  this->View->GetWidget()->embeddedOpenGLWindow()->installEventFilter(this);
  for (auto orientation : { rendering::SliceOrientation::Axial,
         rendering::SliceOrientation::Coronal, rendering::SliceOrientation::Sagittal })
  {
    this->Slices->GetWidget(orientation)->embeddedOpenGLWindow()->installEventFilter(this);
  }

  // Library messages (warnings of a stage, of opening) go to the log from any thread.
  log::SetSink(
    [this](log::Level level, const std::string& message)
    {
      const QString text =
        QString(level == log::Level::Warning ? "warning: " : "") + QString::fromStdString(message);
      QMetaObject::invokeMethod(
        this, [this, text] { this->Log(text); }, Qt::QueuedConnection);
    });

  connect(this->View, &View3D::PoseChanged, this,
    [this]
    {
      // The scrub slider follows with the readout, four times a second: moving it repaints the
      // window's controls, which at every frame would cost the fly-through 1 % of its time.
      this->Slices->SetCameraPose(this->View->GetEndoscopePose());
      this->MiniMap->SetPose(this->View->GetEndoscopePose());
    });
  connect(this->View, &View3D::ViewsChanged, this,
    [this] { this->MiniMap->SetViews(this->View->GetViews()); });
  connect(this->View, &View3D::CoverageChanged, this,
    [this](double fraction)
    {
      this->CoverageLabel->setText(
        fraction < 0 ? QString() : QString("seen %1 %").arg(100.0 * fraction, 0, 'f', 1));
    });
  connect(this->View, &View3D::PlayingChanged, this,
    [this](bool playing) { this->PlayAction->setText(playing ? "Pause" : "Play"); });
  connect(this->View, &View3D::ModeChanged, this,
    [this](int mode)
    {
      for (size_t i = 0; i < this->ViewActions.size(); ++i)
      {
        this->ViewActions[i]->setChecked(static_cast<int>(i) == mode);
      }
    });
  connect(
    this->View, &View3D::Collided, this, [this] { this->statusBar()->showMessage("wall", 300); });
  connect(this->Slices, &SlicePanel::PointClicked, this, &MainWindow::OnSliceClick);
  this->ReadoutTimer.setObjectName("readout-timer");
  this->ReadoutTimer.setInterval(250);
  connect(&this->ReadoutTimer, &QTimer::timeout, this,
    [this]
    {
      this->UpdateReadout();
      this->UpdateWalkControls();
    });
  this->ReadoutTimer.start();
  this->resize(1500, 950);
}

MainWindow::~MainWindow()
{
  log::SetSink({});
  this->Worker->Cancel();
  this->Worker->Wait();
}

void MainWindow::BuildDocks()
{
  this->Panel = new PipelinePanel;
  auto* scroll = new QScrollArea;
  scroll->setWidget(this->Panel);
  scroll->setWidgetResizable(true);
  auto* left = new QDockWidget("Pipeline", this);
  left->setObjectName("pipeline-dock");
  left->setWidget(scroll);
  this->addDockWidget(Qt::LeftDockWidgetArea, left);
  connect(this->Panel, &PipelinePanel::RunRequested, this,
    [this](int stage) { this->RunFrom(static_cast<pipeline::Stage>(stage)); });
  connect(this->Panel, &PipelinePanel::CancelRequested, this, &MainWindow::Cancel);
  connect(this->Panel, &PipelinePanel::ParametersChanged, this,
    [this]
    {
      this->Doc.Parameters = this->Panel->GetParameters();
      this->UpdateMarkers();
    });
  connect(this->Panel, &PipelinePanel::SpeedPreviewRequested, this, &MainWindow::SpeedPreview);

  this->Marks = new BookmarksPanel;
  auto* right = new QDockWidget("Bookmarks and keyframes", this);
  right->setObjectName("bookmarks-dock");
  right->setWidget(this->Marks);
  this->addDockWidget(Qt::RightDockWidgetArea, right);
  connect(this->Marks, &BookmarksPanel::BookmarkRequested, this,
    [this]
    {
      bool ok = false;
      const QString note = QInputDialog::getText(
        this, "Bookmark", "Note (a finding, a landmark):", QLineEdit::Normal, QString(), &ok);
      if (ok)
      {
        this->AddBookmark(note.toStdString());
      }
    });
  connect(this->Marks, &BookmarksPanel::BookmarksChanged, this,
    [this] { this->Doc.Bookmarks = this->Marks->GetBookmarks(); });
  connect(this->Marks, &BookmarksPanel::GoToBookmark, this,
    [this](int index)
    {
      if (index >= 0 && index < static_cast<int>(this->Doc.Bookmarks.size()))
      {
        this->View->FlyTo(this->Doc.Bookmarks[static_cast<size_t>(index)].Pose);
      }
    });
  connect(this->Marks, &BookmarksPanel::KeyframeRequested, this,
    [this] { this->Marks->AddKeyframe(this->View->GetArcLength()); });
  connect(this->Marks, &BookmarksPanel::MoveKeyframeRequested, this,
    [this](int index) { this->Marks->MoveKeyframe(index, this->View->GetArcLength()); });
  connect(this->Marks, &BookmarksPanel::KeyframesChanged, this,
    [this]
    {
      try
      {
        this->View->SetKeyframes(this->Marks->GetKeyframes());
        this->Doc.Keyframes = this->Marks->GetKeyframes();
      }
      catch (const Error& e)
      {
        this->Message("Keyframes", e.what());
        this->Marks->SetKeyframes(this->Doc.Keyframes);
      }
    });
  connect(this->Marks, &BookmarksPanel::PreviewRequested, this,
    [this]
    {
      const auto& keys = this->Doc.Keyframes;
      this->View->ScrubTo(keys.empty() ? 0.0 : std::max(0.0, keys.front().ArcLength - 20.0));
      this->View->Play();
    });

  this->LogView = new QPlainTextEdit;
  this->LogView->setObjectName("log");
  this->LogView->setReadOnly(true);
  this->LogView->setMaximumBlockCount(5000);
  auto* bottom = new QDockWidget("Log", this);
  bottom->setObjectName("log-dock");
  bottom->setWidget(this->LogView);
  this->addDockWidget(Qt::BottomDockWidgetArea, bottom);
  this->resizeDocks({ bottom }, { 110 }, Qt::Vertical);
  this->resizeDocks({ left, right }, { 330, 300 }, Qt::Horizontal);
}

void MainWindow::BuildActions()
{
  QMenu* file = this->menuBar()->addMenu("&File");
  file->addAction(
    "&Open file…", this,
    [this]
    {
      const QString path =
        QFileDialog::getOpenFileName(this, "Open a volume, mesh, path or texture", QString(),
          "Lumen inputs (*.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz *.dcm *.vtp *.vtk *.stl *.ply "
          "*.obj *.png *.jpg *.bmp *.tif *.tiff);;All files (*)");
      if (!path.isEmpty())
      {
        this->Open(path.toStdString());
      }
    },
    QKeySequence::Open);
  file->addAction("Open &folder (run, DICOM, slices)…", this,
    [this]
    {
      const QString path = QFileDialog::getExistingDirectory(this, "Open a folder");
      if (!path.isEmpty())
      {
        this->Open(path.toStdString());
      }
    });
  file->addAction("Open the &phantom", this, [this] { this->OpenPhantom(); });
  file->addSeparator();
  file->addAction("&Load parameters (run.json)…", this,
    [this]
    {
      const QString path =
        QFileDialog::getOpenFileName(this, "Load parameters", QString(), "JSON (*.json)");
      if (!path.isEmpty())
      {
        this->LoadParameters(path.toStdString());
      }
    });
  file->addAction("Save p&arameters…", this,
    [this]
    {
      const QString path =
        QFileDialog::getSaveFileName(this, "Save parameters", "run.json", "JSON (*.json)");
      if (!path.isEmpty())
      {
        this->SaveParameters(path.toStdString());
      }
    });
  file->addAction(
    "&Save results…", this,
    [this]
    {
      const QString path =
        QFileDialog::getExistingDirectory(this, "Save the results into a folder");
      if (!path.isEmpty())
      {
        this->SaveResults(path.toStdString());
      }
    },
    QKeySequence::Save);
  file->addSeparator();
  file->addAction("Screens&hot…", this,
    [this]
    {
      const QString path =
        QFileDialog::getSaveFileName(this, "Screenshot", "view.png", "PNG (*.png)");
      if (path.isEmpty())
      {
        return;
      }
      bool ok = false;
      const QString size = QInputDialog::getText(
        this, "Screenshot", "Size (WIDTHxHEIGHT):", QLineEdit::Normal, "1920x1080", &ok);
      const QStringList parts = size.split('x');
      if (ok && parts.size() == 2)
      {
        this->SaveScreenshot(path.toStdString(), parts[0].toInt(), parts[1].toInt());
      }
    });
  file->addAction("Walk-through &video…", this,
    [this]
    {
      const QString path =
        QFileDialog::getSaveFileName(this, "Video", "walk.ogv", "Ogg Theora (*.ogv)");
      if (path.isEmpty())
      {
        return;
      }
      rendering::VideoParameters p;
      p.Reverse = this->Reverse->isChecked();
      p.Keyframes = this->Doc.Keyframes;
      this->SaveVideo(path.toStdString(), p);
    });
  file->addSeparator();
  file->addAction("&Quit", this, &QWidget::close, QKeySequence::Quit);

  QMenu* view = this->menuBar()->addMenu("&View");
  auto* group = new QActionGroup(this);
  const char* names[] = { "&1 Model", "&2 External", "&3 Fly-through", "&4 Walk-through",
    "&5 Unfolded" };
  for (int i = 0; i < 5; ++i)
  {
    QAction* action = view->addAction(names[i]);
    action->setObjectName(QString("view-") + ViewModeName(static_cast<ViewMode>(i)));
    action->setCheckable(true);
    action->setShortcut(QKeySequence(Qt::Key_1 + i));
    action->setShortcutContext(Qt::WindowShortcut);
    group->addAction(action);
    connect(action, &QAction::triggered, this,
      [this, i]
      {
        this->UserChoseView = true;
        this->ShowView(static_cast<ViewMode>(i));
      });
    this->ViewActions.push_back(action);
  }
  this->ViewActions[0]->setChecked(true);
}

void MainWindow::BuildToolBar()
{
  QToolBar* bar = this->addToolBar("Views");
  bar->setObjectName("toolbar");
  for (QAction* action : this->ViewActions)
  {
    bar->addAction(action);
  }
  bar->addSeparator();
  this->PlayAction = bar->addAction("Play");
  this->PlayAction->setObjectName("play");
  this->PlayAction->setShortcut(QKeySequence(Qt::Key_P));
  connect(this->PlayAction, &QAction::triggered, this,
    [this] { this->View->IsPlaying() ? this->View->Pause() : this->View->Play(); });
  this->Reverse = new QCheckBox("Reverse");
  this->Reverse->setObjectName("reverse");
  connect(this->Reverse, &QCheckBox::toggled, this->View, &View3D::SetReverse);
  bar->addWidget(this->Reverse);
  this->Speed = new QDoubleSpinBox;
  this->Speed->setObjectName("speed");
  this->Speed->setRange(0.5, 500.0);
  this->Speed->setValue(10.0);
  this->Speed->setSuffix(" mm/s");
  connect(this->Speed, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this->View,
    &View3D::SetSpeed);
  bar->addWidget(this->Speed);
  this->Scrub = new QSlider(Qt::Horizontal);
  this->Scrub->setObjectName("scrub");
  this->Scrub->setRange(0, 1000);
  this->Scrub->setMinimumWidth(200);
  this->Scrub->setToolTip("Arc length along the path");
  connect(this->Scrub, &QSlider::sliderMoved, this,
    [this](int value) { this->View->ScrubTo(this->View->GetPathLength() * value / 1000.0); });
  bar->addWidget(this->Scrub);
  bar->addSeparator();
  this->SeenAction = bar->addAction("Seen colours");
  this->SeenAction->setObjectName("seen");
  this->SeenAction->setCheckable(true);
  this->SeenAction->setToolTip(
    "Colour the wall the endoscope has seen (external and unfolded views)");
  connect(this->SeenAction, &QAction::toggled, this->View, &View3D::SetShowSeen);
  QAction* next = bar->addAction("Next unseen");
  next->setObjectName("next-unseen");
  connect(next, &QAction::triggered, this,
    [this]
    {
      if (!this->View->NextUnseen())
      {
        this->statusBar()->showMessage(
          "no unseen patch left that a pose inside the lumen shows", 4000);
      }
    });
  QAction* reset = bar->addAction("Reset coverage");
  connect(reset, &QAction::triggered, this->View, &View3D::ResetCoverage);
}

void MainWindow::BuildStatusBar()
{
  this->ReadoutLabel = new QLabel;
  this->ReadoutLabel->setObjectName("readout");
  this->CoverageLabel = new QLabel;
  this->CoverageLabel->setObjectName("coverage");
  this->ProgressBar = new QProgressBar;
  this->ProgressBar->setObjectName("progress");
  this->ProgressBar->setRange(0, 1000);
  this->ProgressBar->setMaximumWidth(260);
  this->ProgressBar->setVisible(false);
  this->CancelButton = new QPushButton("Cancel");
  this->CancelButton->setObjectName("status-cancel");
  this->CancelButton->setVisible(false);
  connect(this->CancelButton, &QPushButton::clicked, this, &MainWindow::Cancel);
  this->statusBar()->addWidget(this->ReadoutLabel, 1);
  this->statusBar()->addPermanentWidget(this->CoverageLabel);
  this->statusBar()->addPermanentWidget(this->ProgressBar);
  this->statusBar()->addPermanentWidget(this->CancelButton);
}

void MainWindow::ConnectRunner()
{
  connect(this->Worker, &Runner::StageStarted, this,
    [this](int, const QString& name)
    {
      this->ProgressBar->setVisible(true);
      this->CancelButton->setVisible(true);
      this->ProgressBar->setValue(0);
      this->ProgressBar->setFormat(name + " %p%");
      this->Panel->SetRunning(true);
    });
  connect(this->Worker, &Runner::Progressed, this,
    [this](double fraction, const QString& what)
    {
      this->ProgressBar->setValue(static_cast<int>(1000.0 * fraction));
      this->ProgressBar->setFormat(what + " %p%");
    });
  connect(this->Worker, &Runner::StageFinished, this,
    [this](std::shared_ptr<const StageOutput> output) { this->ShowStageOutput(*output); });
  connect(this->Worker, &Runner::ViewsReady, this, &MainWindow::ApplyViews);
  connect(this->Worker, &Runner::SlicesReady, this->Slices, &SlicePanel::SetSlices);
  connect(this->Worker, &Runner::Finished, this,
    [this](bool ok, bool cancelled, const QString& message)
    {
      this->ProgressBar->setVisible(false);
      this->CancelButton->setVisible(false);
      this->Panel->SetRunning(false);
      if (cancelled)
      {
        this->Log("cancelled: the results of the stages that finished are kept");
      }
      else if (!ok)
      {
        this->Message("Lumen", message);
      }
      emit this->JobFinished(ok);
    });
}

bool MainWindow::IsBusy() const
{
  return this->Worker->IsRunning();
}

void MainWindow::Message(const QString& title, const QString& text, bool error)
{
  this->LastMessage = text;
  this->Log((error ? "error: " : "warning: ") + text);
  // Not modal: the window stays usable (and scripted tests keep running).
  auto* box = new QMessageBox(
    error ? QMessageBox::Critical : QMessageBox::Warning, title, text, QMessageBox::Ok, this);
  box->setObjectName("message");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setModal(false);
  box->show();
}

void MainWindow::Log(const QString& line)
{
  this->LogView->appendPlainText(line);
}

QString MainWindow::GetReadout() const
{
  return this->ReadoutLabel->text();
}

void MainWindow::UpdateReadout()
{
  if (!this->View->HasScene())
  {
    this->ReadoutLabel->setText(this->Doc.Result.Volume ? "no surface yet: run the pipeline" : "");
    return;
  }
  const double fps = this->View->GetFramesPerSecond();
  const rendering::CameraReadout readout = rendering::ComputeReadout(
    this->View->GetEndoscopePose(), this->View->GetCollision(), this->View->GetWalkThrough());
  this->ReadoutLabel->setText(
    QString::fromStdString(std::string(ViewModeName(this->View->GetMode())) + " · " +
      rendering::FormatReadout(readout, fps > 0.0 ? fps : -1.0)));
}

void MainWindow::UpdateWalkControls()
{
  const double length = this->View->GetPathLength();
  if (length > 0 && !this->Scrub->isSliderDown())
  {
    this->Scrub->setValue(
      static_cast<int>(std::lround(1000.0 * this->View->GetArcLength() / length)));
  }
}

void MainWindow::ShowView(ViewMode mode)
{
  if (!this->View->SetMode(mode))
  {
    this->statusBar()->showMessage(QString("the %1 view needs %2")
                                     .arg(ViewModeName(mode))
                                     .arg(this->View->HasScene() ? "a path" : "a surface"),
      4000);
  }
  this->ViewActions[static_cast<size_t>(this->View->GetMode())]->setChecked(true);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event)
{
  if (event->mimeData()->hasUrls())
  {
    event->acceptProposedAction();
  }
}

void MainWindow::dropEvent(QDropEvent* event)
{
  for (const QUrl& url : event->mimeData()->urls())
  {
    if (url.isLocalFile())
    {
      this->Open(url.toLocalFile().toStdString());
      break;
    }
  }
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event)
{
  switch (event->type())
  {
    case QEvent::DragEnter:
    case QEvent::DragMove:
    {
      auto* drag = static_cast<QDragMoveEvent*>(event);
      if (drag->mimeData()->hasUrls())
      {
        drag->acceptProposedAction();
      }
      return true;
    }
    case QEvent::Drop:
      this->dropEvent(static_cast<QDropEvent*>(event));
      return true;
    default:
      return QMainWindow::eventFilter(watched, event);
  }
}

void MainWindow::closeEvent(QCloseEvent* event)
{
  this->Worker->Cancel();
  this->Worker->Wait();
  event->accept();
}

void PrepareApplication()
{
  // No alpha channel in the views' windows: VTK draws into framebuffers of its own, and after
  // copying a frame into the window it clears the window's alpha, a masked clear of the whole
  // window that Mesa skips only when there is no alpha to clear (about 1.3 ms a frame of the
  // fly-through at 1024 x 768 on llvmpipe).
  QSurfaceFormat format = QVTKOpenGLStereoWidget::defaultFormat();
  format.setAlphaBufferSize(0);
  QSurfaceFormat::setDefaultFormat(format);
  if (!qEnvironmentVariableIsSet("QT_QPA_UPDATE_IDLE_TIME"))
  {
    qputenv("QT_QPA_UPDATE_IDLE_TIME", "0");
  }
}

} // namespace viewer
} // namespace lumen
