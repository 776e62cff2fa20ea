// Frame times of the rendering library's views against a plain VTK actor of the same mesh, in the
// same run, offscreen at 1280 x 1024, multisampling off, on the medium phantom's run (made once
// through the pipeline library): the model view of the decimated copy, and the fly-through inside
// the full lapped-textured surface (the scene's spatially chunked actors, which frustum culling
// thins, against the same textured mesh as one actor), the camera cycling through poses along
// the path; and the fly-through inside a 667,900-triangle lapped-textured tube (the report's
// size) against the same mesh as one plain actor, the scene's frames while the camera moves and
// its still frames. Run under `xvfb-run -a` (llvmpipe without a GPU).
//
// The slice views follow the endoscope along the same path, one frame per pose, on a 512 x 512 x
// 400 volume at 0.45 x 0.45 x 1.0 mm (the large phantom's grid) with the medium run's surface
// outlined: the whole frame (SetCameraPose, resampling, outline and drawing a 512 x 512 window)
// and, as the counter pose_ms, SetCameraPose with the resampling and the outline brought up to
// date but nothing drawn (resample_ms and outline_ms: those two parts). The outline's cut of the
// triangles near the plane is timed beside a plain vtkCutter of the whole surface at the same
// slices.
#include "lumenMucosaTexture.h"
#include "lumenOffscreenWindow.h"
#include "lumenPipeline.h"
#include "lumenRunViews.h"
#include "lumenScene.h"
#include "lumenSliceView.h"
#include "lumenTubeScene.h"
#include "vtkLumenBSplinePath.h"
#include "vtkLumenLappedTexture.h"
#include "vtkLumenPathCuller.h"
#include "vtkLumenReducedResolutionPass.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCullerCollection.h>
#include <vtkCutter.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPlane.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTexture.h>

#include <benchmark/benchmark.h>

#include <chrono>

#include <memory>

namespace
{

constexpr int Width = 1280;
constexpr int Height = 1024;

const lumen::pipeline::RunResult& MediumRun()
{
  static const lumen::pipeline::RunResult result = []
  {
    lumen::pipeline::RunParameters parameters;
    parameters.Phantom.Size = "medium";
    return lumen::pipeline::ExecuteRun(parameters);
  }();
  return result;
}

const lumen::rendering::Scene& MediumScene()
{
  static const lumen::rendering::Scene scene(lumen::rendering::SceneFromRun(MediumRun()));
  return scene;
}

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

/// A plain actor of `mesh` (with `texture` when given), as a VTK user would make it.
vtkSmartPointer<vtkActor> PlainActor(vtkPolyData* mesh, vtkImageData* texture = nullptr)
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(mesh);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  if (texture)
  {
    vtkNew<vtkTexture> t;
    t->SetInputData(texture);
    t->InterpolateOn();
    t->RepeatOn();
    actor->SetTexture(t);
  }
  return actor;
}

/// Renders frames until the state ends; `place` sets the camera of frame k.
template <class Place>
void Frames(benchmark::State& state, vtkRenderWindow* window, Place place)
{
  window->Render(); // compile the shaders, upload the buffers
  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
  int frame = 0;
  for (auto _ : state)
  {
    place(frame++);
    window->Render();
    if (gl)
    {
      gl->WaitForCompletion();
    }
  }
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ModelView(benchmark::State& state)
{
  const bool lumen = state.range(0) == 1;
  const auto& scene = MediumScene();
  auto window = lumen::test::NewOffscreenWindow(Width, Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.Show(lumen::rendering::View::Model, renderer);
  if (!lumen)
  {
    renderer->RemoveAllViewProps();
    renderer->AddActor(PlainActor(MediumRun().Surface.Decimated));
  }
  state.counters["triangles"] =
    static_cast<double>(MediumRun().Surface.Decimated->GetNumberOfPolys());
  vtkCamera* camera = renderer->GetActiveCamera();
  Frames(state, window, [camera](int) { camera->Azimuth(1.0); });
}

void BM_FlyThrough(benchmark::State& state)
{
  const bool lumen = state.range(0) == 1;
  const auto& scene = MediumScene();
  const auto& run = MediumRun();
  auto window = lumen::test::NewOffscreenWindow(Width, Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.Show(lumen::rendering::View::Internal, renderer, 0.0);
  if (!lumen)
  {
    renderer->RemoveAllViewProps();
    renderer->AddActor(PlainActor(run.Texture->Mesh, run.TextureImage));
  }
  state.counters["triangles"] = static_cast<double>(run.Texture->Mesh->GetNumberOfPolys());
  const double length = scene.GetPathLength();
  Frames(state, window,
    [&](int frame)
    {
      const double at = length * (0.05 + 0.9 * ((frame * 37) % 100) / 100.0);
      scene.PlaceEndoscope(renderer, scene.PathPose(at));
    });
}

/// The fly-through inside the 667,900-triangle tube: mode 0 the same textured mesh as one plain
/// actor, 1 the scene's inside view while the camera moves (Scene::SetMoving, half the width and
/// height), 2 its still (full-detail) frames, 3 moving frames at a third of the width and
/// height. The same poses in each, along the path.
void BM_FlyThroughTube(benchmark::State& state)
{
  const int mode = static_cast<int>(state.range(0));
  const auto& scene = TubeScene();
  auto window = lumen::test::NewOffscreenWindow(Width, Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.Show(lumen::rendering::View::Internal, renderer, 0.0);
  if (mode == 0)
  {
    renderer->RemoveAllViewProps();
    renderer->AddActor(PlainActor(TubeData().Textured, TubeData().Texture));
  }
  scene.SetMoving(renderer, mode == 1 || mode == 3);
  if (mode == 3)
  {
    lumen::rendering::SetMoving(renderer, true, 3);
  }
  state.counters["triangles"] = static_cast<double>(TubeData().Textured->GetNumberOfPolys());
  const double length = scene.GetPathLength();
  int culled = 0;
  vtkLumenPathCuller* culler = nullptr;
  renderer->GetCullers()->InitTraversal();
  while (vtkCuller* c = renderer->GetCullers()->GetNextItem())
  {
    culler = culler ? culler : vtkLumenPathCuller::SafeDownCast(c);
  }
  Frames(state, window,
    [&](int frame)
    {
      culled += culler ? culler->GetNumberOfCulled() : 0;
      const double at = length * (0.05 + 0.9 * ((frame * 37) % 100) / 100.0);
      scene.PlaceEndoscope(renderer, scene.PathPose(at));
    });
  // Chunks beyond the bends in sight that the moving frames left out.
  state.counters["culled"] = benchmark::Counter(culled, benchmark::Counter::kAvgIterations);
}

/// 512 x 512 x 400 short voxels at 0.45 x 0.45 x 1.0 mm over the phantom's field of view, with
/// a pattern (not a constant, which would make the texture upload unrealistically cheap).
vtkImageData* LargeVolume()
{
  static const vtkSmartPointer<vtkImageData> volume = []
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(512, 512, 400);
    image->SetSpacing(0.45, 0.45, 1.0);
    image->SetOrigin(10.0 - 115.2 + 0.225, -20.0 - 115.2 + 0.225, -150.0 - 200.0 + 0.5);
    image->AllocateScalars(VTK_SHORT, 1);
    auto* values = static_cast<short*>(image->GetScalarPointer());
    const size_t count = size_t(512) * 512 * 400;
    for (size_t n = 0; n < count; ++n)
    {
      values[n] = static_cast<short>(int((n * 2654435761u) >> 20) % 2000 - 1000);
    }
    return image;
  }();
  return volume;
}

lumen::rendering::CameraPose PathPoseOfFrame(int frame)
{
  const auto& scene = MediumScene();
  const double at = scene.GetPathLength() * (0.05 + 0.9 * ((frame * 37) % 100) / 100.0);
  return scene.PathPose(at);
}

void BM_SliceView(benchmark::State& state)
{
  const auto orientation = static_cast<lumen::rendering::SliceOrientation>(state.range(0));
  lumen::rendering::SliceView view(LargeVolume(), orientation);
  view.SetSurface(MediumRun().Surface.Mesh);
  auto window = lumen::test::NewOffscreenWindow(512, 512);
  window->AddRenderer(view.GetRenderer());
  view.ResetCamera();
  double seconds[3] = { 0.0, 0.0, 0.0 }; // the pose, the resampling, the outline
  int poses = 0;
  Frames(state, window,
    [&](int frame)
    {
      using Clock = std::chrono::steady_clock;
      const auto start = Clock::now();
      view.SetCameraPose(PathPoseOfFrame(frame));
      const auto posed = Clock::now();
      view.GetSliceImage();
      const auto resampled = Clock::now();
      view.GetSurfaceOutline();
      const auto outlined = Clock::now();
      seconds[0] += std::chrono::duration<double>(posed - start).count();
      seconds[1] += std::chrono::duration<double>(resampled - posed).count();
      seconds[2] += std::chrono::duration<double>(outlined - resampled).count();
      ++poses;
    });
  state.SetLabel(lumen::rendering::SliceOrientationName(orientation));
  const double perPose = 1000.0 / std::max(poses, 1);
  state.counters["pose_ms"] = perPose * (seconds[0] + seconds[1] + seconds[2]);
  state.counters["resample_ms"] = perPose * seconds[1];
  state.counters["outline_ms"] = perPose * seconds[2];
}

void BM_SliceOutline(benchmark::State& state)
{
  const bool lumen = state.range(0) == 1;
  vtkPolyData* surface = MediumRun().Surface.Mesh;
  lumen::rendering::SliceView view(LargeVolume(), lumen::rendering::SliceOrientation::Axial);
  view.SetSurface(surface);
  vtkNew<vtkPlane> plane;
  plane->SetNormal(0.0, 0.0, 1.0);
  vtkNew<vtkCutter> whole;
  whole->SetInputData(surface);
  whole->SetCutFunction(plane);
  whole->GenerateTrianglesOff();
  int frame = 0;
  for (auto _ : state)
  {
    const double z = PathPoseOfFrame(frame++).Position.z();
    if (lumen)
    {
      view.SetSlicePosition(z);
      benchmark::DoNotOptimize(view.GetSurfaceOutline());
    }
    else
    {
      plane->SetOrigin(0.0, 0.0, z);
      whole->Update();
      benchmark::DoNotOptimize(whole->GetOutput());
    }
  }
  state.counters["triangles"] = static_cast<double>(surface->GetNumberOfPolys());
}

} // namespace

BENCHMARK(BM_ModelView)
  ->ArgName("lumen")
  ->Arg(1)
  ->Arg(0)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_FlyThrough)
  ->ArgName("lumen")
  ->Arg(1)
  ->Arg(0)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

BENCHMARK(BM_FlyThroughTube)
  ->ArgName("mode")
  ->Arg(0)
  ->Arg(1)
  ->Arg(2)
  ->Arg(3)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

BENCHMARK(BM_SliceView)
  ->ArgName("orientation")
  ->Arg(0)
  ->Arg(1)
  ->Arg(2)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();
BENCHMARK(BM_SliceOutline)
  ->ArgName("lumen")
  ->Arg(1)
  ->Arg(0)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

BENCHMARK_MAIN();
