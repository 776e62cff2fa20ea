// The Lumen Viewer driven as a trainee would, under Xvfb: the phantom through the pipeline, the
// five views, the walk-through, a seed placed by a click in a slice, bookmarks and keyframes
// saved and reopened, a cancelled segmentation, a responsive event loop while a stage runs, bad
// inputs, and the 3D view against a baseline image. Run one case: lumenViewerTests <name>.
//
// Regenerate the baseline after a deliberate change in how the model view looks:
//   LUMEN_REGENERATE_BASELINES=1 xvfb-run -a lumenViewerTests modelViewMatchesBaseline
#include "lumenViewerBookmarks.h"
#include "lumenViewerBudget.h"
#include "lumenViewerMiniMap.h"
#include "lumenViewerPanel.h"
#include "lumenViewerRunner.h"
#include "lumenViewerSlices.h"
#include "lumenViewerWindow.h"

#include "lumenMeshIO.h"
#include "lumenRegressionImage.h"
#include "lumenTextureIO.h"
#include "lumenVolumeIO.h"
#include "vtkLumenEndoscopeStyle.h"

#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QMimeData>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLWindow>
#include <QProgressBar>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>
#include <QtTest>

#include <dlfcn.h>
#include <link.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCylinderSource.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkTriangleFilter.h>

#include <fstream>
#include <thread>

namespace fs = std::filesystem;
using lumen::viewer::MainWindow;
using lumen::viewer::MiniMapView;
using lumen::viewer::ViewMode;

namespace
{

/// Waits for the window's current job; false on timeout or failure.
bool WaitForJob(MainWindow& window, int timeoutMs = 240000)
{
  QElapsedTimer clock;
  clock.start();
  while (window.IsBusy() && clock.elapsed() < timeoutMs)
  {
    QTest::qWait(50);
  }
  QTest::qWait(100); // the queued results and Finished
  return !window.IsBusy();
}

/// The phantom run once for the tests that need a flown organ.
MainWindow* PhantomWindow()
{
  static MainWindow* window = nullptr;
  if (!window)
  {
    window = new MainWindow;
    window->resize(1200, 800);
    window->show();
    window->OpenPhantom("small");
    WaitForJob(*window);
  }
  return window;
}

Eigen::Vector3d CameraPosition(MainWindow& window)
{
  double p[3];
  window.GetView3D()->GetRenderer()->GetActiveCamera()->GetPosition(p);
  return { p[0], p[1], p[2] };
}

} // namespace

namespace
{
/// Times every event the UI thread handles (the outermost dispatch), so a test can tell the
/// window's own work from the machine being busy.
class TimedApplication : public QApplication
{
public:
  using QApplication::QApplication;
  bool notify(QObject* receiver, QEvent* event) override
  {
    if (this->Depth++ > 0)
    {
      const bool handled = QApplication::notify(receiver, event);
      --this->Depth;
      return handled;
    }
    QElapsedTimer clock;
    clock.start();
    const bool handled = QApplication::notify(receiver, event);
    --this->Depth;
    const qint64 ms = clock.elapsed();
    if (this->Recording && ms > this->Longest)
    {
      this->Longest = ms;
      this->LongestWhat =
        QString("%1 to %2").arg(event->type()).arg(receiver->metaObject()->className());
    }
    return handled;
  }
  int Depth = 0;
  bool Recording = false;
  qint64 Longest = 0;
  QString LongestWhat;
};
} // namespace

class TestViewer : public QObject
{
  Q_OBJECT
private slots:
  void phantomRunsAndFlies();
  void keysSwitchTheFiveViews();
  void seedPlacedByClickInAxialSlice();
  void bookmarksAndKeyframesSurviveSaveAndReopen();
  void cancelKeepsWhatWasLoaded();
  void eventLoopAnswersWhileAStageRuns();
  void badInputsGiveMessages();
  void modelViewMatchesBaseline();
  void screenshotAndReadout();
  void filesDroppedOnTheViewsOpen();
  void timeBudgetSpacesTheWork();
  void organPresetFillsThePanel();
};

void TestViewer::phantomRunsAndFlies()
{
  MainWindow& window = *PhantomWindow();
  QVERIFY(window.GetView3D()->HasScene());
  QVERIFY2(window.GetView3D()->HasPath(), qPrintable(window.GetLastMessage()));
  QVERIFY(window.GetDocument().Result.Evaluation.contains("segmentation"));
  // The first path puts the camera inside the organ, on the walk-through.
  QCOMPARE(window.GetView3D()->GetMode(), ViewMode::WalkThrough);
  const double arc0 = window.GetView3D()->GetArcLength();
  const Eigen::Vector3d p0 = CameraPosition(window);
  window.GetView3D()->SetSpeed(40.0);
  window.GetView3D()->Play();
  // At 40 mm/s the camera is 5 mm on within about 0.2 s here (several seconds under the
  // sanitizers, whose frames take far longer).
  QTRY_VERIFY_WITH_TIMEOUT(window.GetView3D()->GetArcLength() > arc0 + 5.0, 20000);
  window.GetView3D()->Pause();
  const double arc1 = window.GetView3D()->GetArcLength();
  QVERIFY2(arc1 > arc0 + 5.0, qPrintable(QString("arc %1 -> %2").arg(arc0).arg(arc1)));
  QVERIFY((CameraPosition(window) - p0).norm() > 5.0);
  // The mini-map is a view of its own (the 3D view draws the endoscope's frame alone): it shows
  // its picture, and its marker comes to the camera within its budget's interval.
  QCOMPARE(window.GetView3D()->GetRenderWindow()->GetRenderers()->GetNumberOfItems(), 1);
  MiniMapView* map = window.GetMiniMap();
  const auto markerAtCamera = [&]
  {
    vtkMatrix4x4* m = map->GetMarkerActor()->GetUserMatrix();
    const Eigen::Vector3d marker(m->GetElement(0, 3), m->GetElement(1, 3), m->GetElement(2, 3));
    return map->GetMarkerActor()->GetVisibility() &&
      (marker - CameraPosition(window)).norm() < 1e-6;
  };
  QTRY_VERIFY_WITH_TIMEOUT(markerAtCamera(), 5000);
  QTRY_VERIFY_WITH_TIMEOUT(map->HasPicture(), 5000);
  QTest::qWait(300); // the readout timer
  const QString readout = window.GetReadout();
  QVERIFY2(readout.contains("arc"), qPrintable(readout));
  QVERIFY2(readout.contains(QString::number(arc1, 'f', 1)), qPrintable(readout));
}

void TestViewer::keysSwitchTheFiveViews()
{
  MainWindow& window = *PhantomWindow();
  // Xvfb has no window manager to activate the window, and shortcuts need an active window.
  QApplication::setActiveWindow(&window);
  const ViewMode modes[] = { ViewMode::Model, ViewMode::External, ViewMode::FlyThrough,
    ViewMode::WalkThrough, ViewMode::Unfolded };
  for (int i = 0; i < 5; ++i)
  {
    QTest::keyClick(&window, static_cast<Qt::Key>(Qt::Key_1 + i));
    QTest::qWait(50);
    QCOMPARE(window.GetView3D()->GetMode(), modes[i]);
    QVERIFY(window.GetView3D()->GetRenderer()->GetViewProps()->GetNumberOfItems() > 0);
  }
  // The fly-through's endoscope moves with W and stops at the wall.
  window.ShowView(ViewMode::FlyThrough);
  vtkLumenEndoscopeStyle* style = window.GetView3D()->GetEndoscopeStyle();
  const Eigen::Vector3d before = CameraPosition(window);
  style->MoveForward(3.0);
  window.GetView3D()->Render();
  QVERIFY((CameraPosition(window) - before).norm() > 1.0);
}

void TestViewer::seedPlacedByClickInAxialSlice()
{
  MainWindow& window = *PhantomWindow();
  auto* slices = window.GetSlices();
  QVERIFY(slices->HasVolume());
  window.GetPanel()->ClearSeeds();
  window.GetPanel()->SetPickMode(lumen::viewer::PickMode::Seed);
  auto* view = slices->GetSliceView(lumen::rendering::SliceOrientation::Axial);
  QVTKOpenGLStereoWidget* widget = slices->GetWidget(lumen::rendering::SliceOrientation::Axial);
  slices->Render();
  // The pixel at the widget's centre, and the point the slice view says is there.
  const int w = widget->width(), h = widget->height();
  const double ratio = widget->devicePixelRatioF();
  const auto expected =
    view->Pick(static_cast<int>(ratio * w / 2), static_cast<int>(ratio * (h - 1 - h / 2)));
  QVERIFY(expected.has_value());
  // The view is a native window inside the widget: the click goes to that window.
  QTest::mouseClick(
    widget->embeddedOpenGLWindow(), Qt::LeftButton, Qt::NoModifier, QPoint(w / 2, h / 2));
  QTest::qWait(100);
  const auto& seeds = window.GetDocument().Parameters.Segmentation.Seeds;
  QCOMPARE(static_cast<int>(seeds.size()), 1);
  for (int k = 0; k < 3; ++k)
  {
    QVERIFY2(std::abs(seeds[0].Point[k] - (*expected)[k]) < 1e-6,
      qPrintable(QString("axis %1: %2 vs %3").arg(k).arg(seeds[0].Point[k]).arg((*expected)[k])));
  }
  // Axial: the seed lies on the slice through the camera.
  QVERIFY(std::abs(seeds[0].Point[2] - view->GetSlicePosition()) < 1e-6);
  window.GetPanel()->SetPickMode(lumen::viewer::PickMode::Navigate);
  window.GetPanel()->ClearSeeds();
}

void TestViewer::bookmarksAndKeyframesSurviveSaveAndReopen()
{
  MainWindow& window = *PhantomWindow();
  window.GetView3D()->ScrubTo(30.0);
  window.AddBookmark("polyp at the cardia");
  window.GetBookmarks()->AddKeyframe(40.0);
  QCOMPARE(static_cast<int>(window.GetDocument().Bookmarks.size()), 1);
  QCOMPARE(static_cast<int>(window.GetDocument().Keyframes.size()), 1);
  QTemporaryDir folder;
  QVERIFY(window.SaveResults(folder.path().toStdString()));
  for (const char* name : { "run.json", "surface.vtp", "path.vtp", "mask.nrrd", "bookmarks.json",
         "path-keyframes.json", "volume.nrrd" })
  {
    QVERIFY2(fs::exists(fs::path(folder.path().toStdString()) / name), name);
  }
  MainWindow reopened;
  reopened.show();
  QVERIFY(reopened.Open(folder.path().toStdString()));
  QVERIFY(WaitForJob(reopened));
  const auto& d = reopened.GetDocument();
  QCOMPARE(static_cast<int>(d.Bookmarks.size()), 1);
  QCOMPARE(QString::fromStdString(d.Bookmarks[0].Note), QString("polyp at the cardia"));
  QVERIFY(
    (d.Bookmarks[0].Pose.Position - window.GetDocument().Bookmarks[0].Pose.Position).norm() < 1e-9);
  QCOMPARE(static_cast<int>(d.Keyframes.size()), 1);
  QCOMPARE(d.Keyframes[0].ArcLength, 40.0);
  QVERIFY(reopened.GetView3D()->HasPath());
  QCOMPARE(static_cast<int>(reopened.GetView3D()->GetKeyframes().size()), 1);
  // Clean up the shared window for the next tests.
  window.GetBookmarks()->SetBookmarks({});
  window.GetBookmarks()->SetKeyframes({});
}

void TestViewer::cancelKeepsWhatWasLoaded()
{
  MainWindow& window = *PhantomWindow();
  vtkPolyData* surface = window.GetDocument().Result.Surface.Mesh;
  QVERIFY(surface);
  QSignalSpy finished(&window, &MainWindow::JobFinished);
  QVERIFY(window.RunFrom(lumen::pipeline::Stage::Segmentation));
  QTest::qWait(300);
  QVERIFY(window.IsBusy());
  QElapsedTimer clock;
  clock.start();
  window.Cancel();
  while (window.IsBusy() && clock.elapsed() < 5000)
  {
    QTest::qWait(10);
  }
  QVERIFY2(clock.elapsed() <= 500, qPrintable(QString("cancel took %1 ms").arg(clock.elapsed())));
  QTest::qWait(50);
  QVERIFY(!finished.isEmpty());
  QCOMPARE(finished.last().at(0).toBool(), false);
  QVERIFY(window.GetDocument().Result.Surface.Mesh.Get() == surface);
  QVERIFY(window.GetView3D()->HasPath());
  window.ShowView(ViewMode::External);
  QCOMPARE(window.GetView3D()->GetMode(), ViewMode::External);
}

void TestViewer::eventLoopAnswersWhileAStageRuns()
{
  MainWindow window;
  window.show();
  // The window's first paint (its OpenGL contexts) is not a stage.
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QTest::qWait(500);
  // Measured while a pipeline stage runs (from the source's start to the evaluation's end);
  // the first frame of the finished organ is drawn after them and timed on its own below.
  bool staging = false;
  QObject::connect(window.GetRunner(), &lumen::viewer::Runner::StageStarted,
    [&](int stage, const QString&) { staging = staging || stage >= 0; });
  QObject::connect(window.GetRunner(), &lumen::viewer::Runner::StageFinished,
    [&](std::shared_ptr<const lumen::viewer::StageOutput> output)
    { staging = staging && output->Stage != lumen::pipeline::Stage::Evaluation; });
  QElapsedTimer gap;
  qint64 worst = 0;
  int ticks = 0;
  QTimer probe;
  probe.setInterval(10);
  gap.start();
  QObject::connect(&probe, &QTimer::timeout,
    [&]
    {
      const qint64 g = gap.restart();
      if (staging && g > worst)
      {
        worst = g;
        qInfo("longest gap so far: %lld ms, during: %s", g,
          qPrintable(window.findChild<QProgressBar*>("progress")->format()));
      }
      ticks += staging ? 1 : 0;
    });
  auto* app = static_cast<TimedApplication*>(QCoreApplication::instance());
  app->Longest = 0;
  app->Recording = true;
  probe.start();
  window.OpenPhantom("small");
  QVERIFY(WaitForJob(window));
  probe.stop();
  app->Recording = false;
  qInfo("the longest event the window handled: %lld ms (%s)", app->Longest,
    qPrintable(app->LongestWhat));
  QVERIFY(window.GetView3D()->HasPath());
  QVERIFY2(ticks > 20, qPrintable(QString("the probe ran %1 times during the stages").arg(ticks)));
  QVERIFY2(worst <= 100, qPrintable(QString("the event loop blocked %1 ms").arg(worst)));
  // Nothing the window does itself (the first frame of the organ included) holds it for long.
  QVERIFY2(app->Longest <= 250, qPrintable(QString("an event took %1 ms").arg(app->Longest)));
}

void TestViewer::badInputsGiveMessages()
{
  MainWindow window;
  window.show();
  QTemporaryDir folder;
  const fs::path dir = folder.path().toStdString();
  // A broken volume: a NRRD header promising data that is not there.
  {
    std::ofstream out(dir / "broken.nrrd");
    out << "NRRD0004\ntype: short\ndimension: 3\nsizes: 64 64 64\nencoding: raw\n\n12345";
  }
  QVERIFY(window.Open(dir / "broken.nrrd"));
  WaitForJob(window);
  QVERIFY2(window.GetLastMessage().contains("broken.nrrd"), qPrintable(window.GetLastMessage()));
  QVERIFY(!window.GetDocument().Result.Volume);
  // A mesh with holes: an open cylinder.
  vtkNew<vtkCylinderSource> cylinder;
  cylinder->CappingOff();
  cylinder->SetResolution(32);
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(cylinder->GetOutputPort());
  triangles->Update();
  lumen::io::WriteMesh(triangles->GetOutput(), dir / "open.vtp");
  QVERIFY(window.Open(dir / "open.vtp"));
  QVERIFY(WaitForJob(window));
  QVERIFY2(window.GetLastMessage().contains("open.vtp") && window.GetLastMessage().contains("open"),
    qPrintable(window.GetLastMessage()));
  QVERIFY(window.GetView3D()->HasScene()); // shown all the same, in the model view
  // A DICOM file the check lets through and on which GDCM's assertion aborts: the read's child
  // process ends, this one goes on.
  const fs::path dicom = dir / "dicom";
  fs::create_directories(dicom);
  fs::copy_file(fs::path(LUMEN_TEST_FUZZ_CORPUS_DIR) / "dicom" /
      "regression-gdcm-bits-stored-above-allocated-contained.dcm",
    dicom / "slice.dcm");
  QVERIFY(window.Open(dicom));
  WaitForJob(window);
  QVERIFY2(window.GetLastMessage().contains("dicom") &&
      window.GetLastMessage().contains("GDCM crashed on it"),
    qPrintable(window.GetLastMessage()));
  QVERIFY(window.GetView3D()->HasScene()); // the mesh stays
  // A missing texture.
  QVERIFY(!window.Open(dir / "missing.png"));
  QVERIFY2(window.GetLastMessage().contains("missing.png") &&
      window.GetLastMessage().contains("no such file"),
    qPrintable(window.GetLastMessage()));
  // A texture without a textured surface to put it on.
  vtkNew<vtkImageData> texture;
  texture->SetDimensions(4, 4, 1);
  texture->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  lumen::io::WriteTexture(texture, dir / "texture.png");
  QVERIFY(window.Open(dir / "texture.png"));
  WaitForJob(window);
  QVERIFY2(window.GetLastMessage().contains("texture.png") &&
      window.GetLastMessage().contains("textured surface"),
    qPrintable(window.GetLastMessage()));
  QVERIFY(window.GetView3D()->HasScene()); // what was open stays
  window.ShowView(ViewMode::External);
  QCOMPARE(window.GetView3D()->GetMode(), ViewMode::External);
}

void TestViewer::modelViewMatchesBaseline()
{
  MainWindow& window = *PhantomWindow();
  window.resize(1200, 800);
  window.ShowView(ViewMode::Model);
  QTest::qWait(100);
  vtkRenderWindow* rw = window.GetView3D()->GetRenderWindow();
  // A fixed-size 3D view so the baseline does not depend on the window's layout.
  window.GetView3D()->GetWidget()->setFixedSize(640, 480);
  QTest::qWait(200);
  window.GetView3D()->SetMode(ViewMode::Model);
  window.GetView3D()->Render();
  const std::string baseline = std::string(LUMEN_TEST_BASELINE_DIR) + "/Viewer-model.png";
  if (std::getenv("LUMEN_REGENERATE_BASELINES"))
  {
    lumen::test::WriteWindowPng(rw, baseline);
  }
  QVERIFY2(fs::exists(baseline), "regenerate it with LUMEN_REGENERATE_BASELINES=1");
  QCOMPARE(lumen::test::CompareWithBaseline(rw, baseline), static_cast<int>(vtkTesting::PASSED));
  window.GetView3D()->GetWidget()->setMinimumSize(0, 0);
  window.GetView3D()->GetWidget()->setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX);
}

void TestViewer::screenshotAndReadout()
{
  MainWindow& window = *PhantomWindow();
  QTemporaryDir folder;
  window.ShowView(ViewMode::FlyThrough);
  const fs::path shot = fs::path(folder.path().toStdString()) / "fly.png";
  QVERIFY2(window.SaveScreenshot(shot, 320, 240), qPrintable(window.GetLastMessage()));
  vtkSmartPointer<vtkImageData> image = lumen::io::ReadVolume(shot);
  int dims[3];
  image->GetDimensions(dims);
  QCOMPARE(dims[0], 320);
  QCOMPARE(dims[1], 240);
  // The window still draws after the offscreen render.
  window.GetView3D()->Render();
  QTest::qWait(300);
  QVERIFY2(window.GetReadout().contains("wall"), qPrintable(window.GetReadout()));
  QVERIFY(!window.SaveScreenshot(fs::path(folder.path().toStdString()) / "big.png", 0, 100));
  QVERIFY2(window.GetLastMessage().contains("size"), qPrintable(window.GetLastMessage()));
}

void TestViewer::filesDroppedOnTheViewsOpen()
{
  // The 3D view and the slices are native windows of their own: a file dropped on them opens
  // as it does on the rest of the window.
  MainWindow window;
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QTemporaryDir folder;
  QWindow* targets[] = { window.GetView3D()->GetWidget()->embeddedOpenGLWindow(),
    window.GetSlices()
      ->GetWidget(lumen::rendering::SliceOrientation::Coronal)
      ->embeddedOpenGLWindow() };
  for (QWindow* target : targets)
  {
    const std::string name = std::string("dropped-") + (target == targets[0] ? "3d" : "slice");
    const fs::path file = fs::path(folder.path().toStdString()) / (name + ".nrrd");
    {
      std::ofstream out(file);
      out << "NRRD0004\ntype: short\ndimension: 3\nsizes: 64 64 64\nencoding: raw\n\n12345";
    }
    QMimeData data;
    data.setUrls({ QUrl::fromLocalFile(QString::fromStdString(file.string())) });
    QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &data, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(target, &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &data, Qt::LeftButton, Qt::NoModifier);
    QCoreApplication::sendEvent(target, &drop);
    WaitForJob(window);
    // The broken volume's own message says the drop reached Open.
    QVERIFY2(window.GetLastMessage().contains(QString::fromStdString(name + ".nrrd")),
      qPrintable(window.GetLastMessage()));
  }
  // Something that is not a file is not taken.
  QMimeData text;
  text.setText("not a file");
  QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &text, Qt::LeftButton, Qt::NoModifier);
  enter.setAccepted(false);
  QCoreApplication::sendEvent(targets[0], &enter);
  QVERIFY(!enter.isAccepted());
}

void TestViewer::timeBudgetSpacesTheWork()
{
  // At most 10 % of the time: a run of 20 ms is followed by a wait of 200 ms, not the minimum.
  lumen::viewer::TimeBudget budget(50, 0.1);
  QVERIFY(budget.Due());
  budget.Run([] { std::this_thread::sleep_for(std::chrono::milliseconds(20)); });
  QVERIFY(budget.GetLastMs() >= 20.0);
  QVERIFY(!budget.Due());
  QVERIFY2(budget.Wait() > 150 && budget.Wait() <= int(budget.GetLastMs() / 0.1) + 1,
    qPrintable(QString::number(budget.Wait())));
  // Quick work: the minimum sets the pace.
  budget.Run([] {});
  QVERIFY(budget.Wait() > 40 && budget.Wait() <= 50);
  QTest::qWait(60);
  QVERIFY(budget.Due());
  // Work booked later (a frame Qt shows after the run) lengthens the wait as the run's own would.
  budget.Run([] {});
  budget.Book(30.0);
  QVERIFY(budget.GetLastMs() >= 30.0);
  QVERIFY2(budget.Wait() > 250, qPrintable(QString::number(budget.Wait())));
  // A window's shown frame is booked: its update request through its swap.
  lumen::viewer::TimeBudget shown(50, 0.1);
  shown.Run([] {});
  const double before = shown.GetLastMs();
  QOpenGLWindow window;
  window.resize(64, 64);
  new lumen::viewer::PresentationBooking(&window, &shown);
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QSignalSpy swapped(&window, &QOpenGLWindow::frameSwapped);
  window.update();
  QVERIFY(swapped.wait(2000));
  QVERIFY2(shown.GetLastMs() > before, qPrintable(QString::number(shown.GetLastMs())));
}

void TestViewer::organPresetFillsThePanel()
{
  // A panel of its own: choosing an organ fills the widgets from its preset, and a widget's
  // change reaches the parameters the stages run with.
  lumen::viewer::PipelinePanel panel;
  QSignalSpy changed(&panel, &lumen::viewer::PipelinePanel::ParametersChanged);
  auto* organ = panel.findChild<QComboBox*>("organ");
  auto* joinGap = panel.findChild<QDoubleSpinBox*>("join_gap_mm");
  QVERIFY(organ && joinGap);
  QCOMPARE(joinGap->value(), 0.0);
  organ->setCurrentText("colon");
  QCOMPARE(panel.GetParameters().Segmentation.JoinGapMm, 20.0);
  QCOMPARE(joinGap->value(), 20.0);
  QVERIFY(changed.count() >= 1);
  joinGap->setValue(7.5);
  QCOMPARE(panel.GetParameters().Segmentation.JoinGapMm, 7.5);
  // Another organ's preset leaves joining off.
  organ->setCurrentText("airway");
  QCOMPARE(panel.GetParameters().Segmentation.JoinGapMm, 0.0);
  QCOMPARE(joinGap->value(), 0.0);
}

#if defined(__SANITIZE_ADDRESS__)
namespace
{
int PinModule(dl_phdr_info* info, size_t, void*)
{
  const std::string name = info->dlpi_name ? info->dlpi_name : "";
  if (name.find("_dri.so") != std::string::npos || name.find("/plugins/") != std::string::npos ||
    name.find("libGLX") != std::string::npos || name.find("libgallium") != std::string::npos)
  {
    dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  }
  return 0;
}

/// LeakSanitizer looks at the leaks after the GL driver and Qt's plugins are unloaded, when the
/// frames in them can no longer be named or suppressed: a context made current once loads them,
/// and each is then kept loaded until the process ends.
void PinGlModules()
{
  QOffscreenSurface surface;
  surface.create();
  QOpenGLContext context;
  if (context.create() && context.makeCurrent(&surface))
  {
    context.doneCurrent();
  }
  dl_iterate_phdr(PinModule, nullptr);
}
} // namespace
#endif

int main(int argc, char** argv)
{
  lumen::viewer::PrepareApplication();
  TimedApplication application(argc, argv);
#if defined(__SANITIZE_ADDRESS__)
  PinGlModules();
#endif
  TestViewer test;
  return QTest::qExec(&test, argc, argv);
}

#include "TestViewer.moc"
