// The viewer's fly-through against the rendering library's offscreen frames, in the same run:
// the report's 667,900-triangle lapped-textured tube (lumenTubeScene.h), a 1024 x 768 view,
// full-detail frames at the same poses along the path. The window draws its 3D view, moves its
// mini-map's marker and its three slice views with the camera (each redraw and each coverage
// update within its time budget) and keeps the coverage, as a trainee's flight does; the
// offscreen window draws the scene alone. Run under `xvfb-run -a -s "-screen 0 1920x1200x24"`
// (llvmpipe without a GPU). To see what the window's parts cost, LUMEN_BENCHMARK_HIDE_SLICES,
// LUMEN_BENCHMARK_NO_MINIMAP and LUMEN_BENCHMARK_NO_COVERAGE (any value) leave the slices, the
// mini-map or the coverage out, and LUMEN_BENCHMARK_EVENT_TIMES prints at the end how long the
// Qt events took, by receiver and event type (outermost events only).
#include "lumenOffscreenWindow.h"
#include "lumenTubeScene.h"
#include "lumenViewerMiniMap.h"
#include "lumenViewerRunner.h"
#include "lumenViewerSlices.h"
#include "lumenViewerView3D.h"
#include "lumenViewerWindow.h"

#include <QApplication>
#include <QSurfaceFormat>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>

#include <vtkCallbackCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPointData.h>
#include <vtkQuadricDecimation.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace
{

constexpr int Width = 1024;
constexpr int Height = 768;
/// Frames per block of the interleaved benchmark.
constexpr int BlockFrames = 24;

const lumen::rendering::SceneData& TubeData()
{
  static const lumen::rendering::SceneData data = lumen::test::TubeSceneData();
  return data;
}

const lumen::rendering::Scene& TubeScene()
{
  static const lumen::rendering::Scene scene(TubeData());
  return scene;
}

lumen::rendering::CameraPose PoseOfFrame(int frame)
{
  const auto& scene = TubeScene();
  return scene.PathPose(scene.GetPathLength() * (0.05 + 0.9 * ((frame * 37) % 100) / 100.0));
}

/// A CT-like volume over the tube's bounds (1 mm voxels), for the slice views.
vtkSmartPointer<vtkImageData> TubeVolume()
{
  double bounds[6];
  TubeData().Surface->GetBounds(bounds);
  auto image = vtkSmartPointer<vtkImageData>::New();
  int dims[3];
  for (int a = 0; a < 3; ++a)
  {
    dims[a] = static_cast<int>(bounds[2 * a + 1] - bounds[2 * a]) + 11;
  }
  image->SetDimensions(dims);
  image->SetOrigin(bounds[0] - 5.0, bounds[2] - 5.0, bounds[4] - 5.0);
  image->AllocateScalars(VTK_SHORT, 1);
  auto* values = static_cast<short*>(image->GetScalarPointer());
  for (vtkIdType n = 0; n < image->GetNumberOfPoints(); ++n)
  {
    values[n] = static_cast<short>(int((n * 2654435761u) >> 20) % 400 - 100);
  }
  return image;
}

/// The viewer's main window showing the tube, made once.
lumen::viewer::MainWindow& TubeWindow()
{
  static lumen::viewer::MainWindow* window = []
  {
    auto* w = new lumen::viewer::MainWindow;
    w->resize(1900, 1100);
    w->GetView3D()->GetWidget()->setFixedSize(Width, Height);
    if (std::getenv("LUMEN_BENCHMARK_HIDE_SLICES"))
    {
      w->GetSlices()->hide();
    }
    w->show();
    QApplication::processEvents();
    lumen::pipeline::RunResult result;
    result.Surface.Mesh = TubeData().Surface;
    result.Surface.Quality = lumen::surface::AnalyzeSurface(TubeData().Surface);
    // The model-view copy a run makes (about 28,500 triangles), which the mini-map draws.
    vtkNew<vtkQuadricDecimation> decimate;
    decimate->SetInputData(TubeData().Surface);
    decimate->SetTargetReduction(1.0 - 28547.0 / TubeData().Surface->GetNumberOfPolys());
    decimate->Update();
    result.Surface.Decimated = decimate->GetOutput();
    lumen::texture::TextureStageResult texture;
    texture.Mesh = TubeData().Textured;
    result.Texture = texture;
    result.TextureImage = TubeData().Texture;
    result.Path.Path = TubeData().Path;
    auto views =
      std::make_shared<lumen::viewer::ViewBundle>(lumen::viewer::BuildViews(result, nullptr, {}));
    if (std::getenv("LUMEN_BENCHMARK_NO_COVERAGE"))
    {
      views->Coverage = nullptr;
    }
    w->GetView3D()->SetViews(views);
    w->GetSlices()->SetSlices(lumen::viewer::BuildSlices(TubeVolume(), TubeData().Surface));
    w->GetView3D()->FlyTo(PoseOfFrame(0));
    if (std::getenv("LUMEN_BENCHMARK_NO_MINIMAP"))
    {
      w->GetMiniMap()->hide();
    }
    for (int i = 0; i < 20; ++i)
    {
      QApplication::processEvents();
    }
    return w;
  }();
  return *window;
}

void Finish(vtkRenderWindow* window)
{
  if (auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window))
  {
    gl->WaitForCompletion();
  }
}

/// An offscreen window of the view's size showing the tube from inside at the first pose, as the
/// rendering library draws it without the viewer.
vtkSmartPointer<vtkRenderWindow> OffscreenInside(vtkRenderer* renderer)
{
  auto window = lumen::test::NewOffscreenWindow(Width, Height);
  window->AddRenderer(renderer);
  TubeScene().ShowInside(renderer, PoseOfFrame(0));
  window->Render();
  return window;
}

void BM_FlyThroughOffscreen(benchmark::State& state)
{
  const auto& scene = TubeScene();
  vtkNew<vtkRenderer> renderer;
  const auto window = OffscreenInside(renderer);
  int frame = 0;
  for (auto _ : state)
  {
    scene.PlaceEndoscope(renderer, PoseOfFrame(++frame));
    window->Render();
    Finish(window);
  }
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_FlyThroughWindow(benchmark::State& state)
{
  lumen::viewer::MainWindow& window = TubeWindow();
  lumen::viewer::View3D* view = window.GetView3D();
  int frame = 0;
  for (auto _ : state)
  {
    view->FlyTo(PoseOfFrame(++frame)); // draws the frame
    Finish(view->GetRenderWindow());
    QApplication::processEvents(); // the mini-map, slices, coverage and status bar
  }
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["coverage_percent"] = 100.0 * view->GetCoverage();
}

/// The two side by side, block by block: each iteration draws BlockFrames poses offscreen, then
/// the same poses in the window, so a drift of the machine's speed (here up to a third within
/// minutes) falls on both alike, while within a block the window's timers (slices, coverage,
/// status bar) run as often per frame as in a real flight. Counters, medians over the blocks of
/// their mean frame times (ms): offscreen, window, the window's draw before the events that follow
/// it (draw_ms), and window / offscreen.
void BM_FlyThroughInterleaved(benchmark::State& state)
{
  const auto& scene = TubeScene();
  vtkNew<vtkRenderer> renderer;
  const auto offscreen = OffscreenInside(renderer);
  lumen::viewer::MainWindow& window = TubeWindow();
  lumen::viewer::View3D* view = window.GetView3D();
  long presented = 0;
  const QMetaObject::Connection counting =
    QObject::connect(view->GetWidget()->embeddedOpenGLWindow(), &QOpenGLWindow::frameSwapped,
      [&presented] { ++presented; });
  // How often the linked views are shown while the 3D view flies (their budgets' price).
  long miniMapShown = 0;
  long slicesShown = 0;
  std::vector<QMetaObject::Connection> linked{ QObject::connect(
    window.GetMiniMap()->GetWidget()->embeddedOpenGLWindow(), &QOpenGLWindow::frameSwapped,
    [&miniMapShown] { ++miniMapShown; }) };
  for (auto orientation :
    { lumen::rendering::SliceOrientation::Axial, lumen::rendering::SliceOrientation::Coronal,
      lumen::rendering::SliceOrientation::Sagittal })
  {
    linked.push_back(
      QObject::connect(window.GetSlices()->GetWidget(orientation)->embeddedOpenGLWindow(),
        &QOpenGLWindow::frameSwapped, [&slicesShown] { ++slicesShown; }));
  }

  // Per block: the mean frame time offscreen, in the window, and of the window's own draw.
  std::vector<double> offscreenMs;
  std::vector<double> windowMs;
  std::vector<double> drawMs;
  std::vector<double> ratios;
  int frame = 0;
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point a, Clock::time_point b)
  { return std::chrono::duration<double, std::milli>(b - a).count(); };
  for (auto _ : state)
  {
    auto start = Clock::now();
    for (int k = 0; k < BlockFrames; ++k)
    {
      scene.PlaceEndoscope(renderer, PoseOfFrame(frame + k));
      offscreen->Render();
      Finish(offscreen);
    }
    offscreenMs.push_back(ms(start, Clock::now()) / BlockFrames);
    double draw = 0.0;
    start = Clock::now();
    for (int k = 0; k < BlockFrames; ++k)
    {
      const auto before = Clock::now();
      view->FlyTo(PoseOfFrame(frame + k)); // draws the frame
      Finish(view->GetRenderWindow());
      draw += ms(before, Clock::now());
      // Qt shows the frame on its update request, which the draw posts (with no delay, as
      // PrepareApplication sets): the events run until it is on screen, so every frame drawn is
      // also shown (and paid for).
      const long shown = presented;
      QApplication::processEvents(); // the mini-map, slices, coverage, status bar; Qt's part
      while (presented == shown && ms(before, Clock::now()) < 1000.0)
      {
        QApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
      }
    }
    windowMs.push_back(ms(start, Clock::now()) / BlockFrames);
    drawMs.push_back(draw / BlockFrames);
    ratios.push_back(windowMs.back() / offscreenMs.back());
    frame += BlockFrames;
  }
  auto median = [](std::vector<double> v)
  {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["offscreen_ms"] = median(offscreenMs);
  state.counters["window_ms"] = median(windowMs);
  state.counters["draw_ms"] = median(drawMs);
  state.counters["window_over_offscreen"] = median(ratios);
  // Per second of the window's flight (the linked views are drawn only in its blocks).
  double flying = 0.0;
  for (double m : windowMs)
  {
    flying += m * BlockFrames / 1000.0;
  }
  state.counters["minimap_per_s"] = static_cast<double>(miniMapShown) / flying;
  state.counters["slices_per_s"] = static_cast<double>(slicesShown) / flying;
  QObject::disconnect(counting);
  for (const auto& c : linked)
  {
    QObject::disconnect(c);
  }
}

} // namespace

BENCHMARK(BM_FlyThroughInterleaved)->Unit(benchmark::kMillisecond)->MinTime(9.0)->Repetitions(5);
BENCHMARK(BM_FlyThroughOffscreen)->Unit(benchmark::kMillisecond)->MinTime(3.0)->Repetitions(5);
BENCHMARK(BM_FlyThroughWindow)->Unit(benchmark::kMillisecond)->MinTime(3.0)->Repetitions(5);

/// Times every outermost event Qt delivers, by receiver (class and object name) and event type.
class TimingApplication : public QApplication
{
public:
  TimingApplication(int& argc, char** argv)
    : QApplication(argc, argv)
  {
  }

  bool notify(QObject* receiver, QEvent* event) override
  {
    if (this->Depth > 0)
    {
      return QApplication::notify(receiver, event);
    }
    const std::string key = std::string(receiver->metaObject()->className()) + " '" +
      receiver->objectName().toStdString() + "' event " + std::to_string(event->type());
    ++this->Depth;
    const auto start = std::chrono::steady_clock::now();
    const bool handled = QApplication::notify(receiver, event);
    const auto end = std::chrono::steady_clock::now();
    --this->Depth;
    auto& entry = this->Times[key];
    entry.first += std::chrono::duration<double, std::milli>(end - start).count();
    ++entry.second;
    return handled;
  }

  void Print() const
  {
    std::vector<std::pair<double, std::string>> rows;
    for (const auto& [key, entry] : this->Times)
    {
      rows.emplace_back(entry.first, key + " x" + std::to_string(entry.second));
    }
    std::sort(rows.rbegin(), rows.rend());
    for (size_t i = 0; i < rows.size() && i < 25; ++i)
    {
      std::printf("%10.1f ms  %s\n", rows[i].first, rows[i].second.c_str());
    }
  }

private:
  int Depth = 0;
  std::map<std::string, std::pair<double, long>> Times;
};

int main(int argc, char** argv)
{
  lumen::viewer::PrepareApplication();
  TimingApplication application(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (std::getenv("LUMEN_BENCHMARK_EVENT_TIMES"))
  {
    application.Print();
  }
  return 0;
}
