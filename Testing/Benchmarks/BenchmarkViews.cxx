// Frame times of the rendering library's views against a plain VTK actor of the same mesh, in the
// same run, offscreen at 1280 x 1024, multisampling off, on the medium phantom's run (made once
// through the pipeline library): the model view of the decimated copy, and the fly-through inside
// the full lapped-textured surface (the scene's spatially chunked actors, which frustum culling
// thins, against the same textured mesh as one actor), the camera cycling through poses along
// the path. Run under `xvfb-run -a` (llvmpipe without a GPU).
#include "lumenOffscreenWindow.h"
#include "lumenPipeline.h"
#include "lumenRunViews.h"
#include "lumenScene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTexture.h>

#include <benchmark/benchmark.h>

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

BENCHMARK_MAIN();
