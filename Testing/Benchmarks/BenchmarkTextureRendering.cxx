// Frame time of the two texture methods at the report's 667,900 triangles, in the same run:
// the organ-like tube drawn plain (white), with the shader mucosa texture (solid procedural
// noise in the fragment shader, no texture coordinates) and with the lapped texture (a plain
// vtkTexture on vtkLumenLappedTexture's output), offscreen, multisampling off, from inside the
// tube looking along it as the endoscope does (the surface fills the window). Run under
// `xvfb-run -a` (Debian's VTK renders through GLX): llvmpipe on a machine without a GPU.
#include "lumenLappedTextureActors.h"
#include "lumenMucosaShader.h"
#include "lumenMucosaTexture.h"
#include "lumenOffscreenWindow.h"
#include "vtkLumenLappedTexture.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <benchmark/benchmark.h>

#include <cmath>

namespace
{

// 667,900 triangles: 2 x 50 around x 6,679 rings 0.1 mm apart (radius 10 mm, 668 mm long),
// with a gentle bend so the view along it is not a symmetric tunnel.
vtkSmartPointer<vtkPolyData> MakeTube()
{
  const int around = 50, along = 6679;
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(static_cast<vtkIdType>(around) * (along + 1));
  for (int j = 0; j <= along; ++j)
  {
    const double z = 0.1 * j;
    const double bend = 4.0 * std::sin(z / 40.0);
    for (int i = 0; i < around; ++i)
    {
      const double a = 2.0 * M_PI * i / around;
      points->SetPoint(
        static_cast<vtkIdType>(j) * around + i, 10.0 * std::cos(a) + bend, 10.0 * std::sin(a), z);
    }
  }
  vtkNew<vtkCellArray> polys;
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const vtkIdType a = static_cast<vtkIdType>(j) * around + i;
      const vtkIdType b = static_cast<vtkIdType>(j) * around + (i + 1) % around;
      const vtkIdType t0[3] = { a, b + around, b };
      const vtkIdType t1[3] = { a, a + around, b + around };
      polys->InsertNextCell(3, t0);
      polys->InsertNextCell(3, t1);
    }
  }
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->Update();
  return normals->GetOutput();
}

const vtkSmartPointer<vtkPolyData>& Tube()
{
  static vtkSmartPointer<vtkPolyData> tube = MakeTube();
  return tube;
}

enum Mode
{
  Plain = 0,
  Shader = 1,
  Lapped = 2,
  Splotches = 3
};

void BM_TubeFrame(benchmark::State& state)
{
  const Mode mode = static_cast<Mode>(state.range(0));
  vtkNew<vtkRenderer> renderer;
  std::vector<vtkSmartPointer<vtkActor>> actors;
  if (mode == Plain || mode == Shader)
  {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(Tube());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
    if (mode == Shader)
    {
      lumen::rendering::ApplyMucosaShader(actor);
    }
    actors.push_back(actor);
  }
  else
  {
    auto texture = lumen::texture::GenerateMucosaTexture({});
    vtkNew<vtkLumenLappedTexture> lapped;
    lapped->SetInputData(Tube());
    if (mode == Splotches)
    {
      texture = lumen::rendering::CombineTextureAndMask(
        texture, lumen::texture::GenerateSplotchMask(512, 0.75));
      lapped->SetAlphaMask(texture);
    }
    lapped->Update();
    actors = lumen::rendering::MakeLappedTextureActors(lapped->GetOutput(), texture);
    state.counters["cells"] = static_cast<double>(lapped->GetOutput()->GetNumberOfPolys());
  }
  for (auto& actor : actors)
  {
    renderer->AddActor(actor);
  }
  vtkSmartPointer<vtkRenderWindow> window = lumen::test::NewOffscreenWindow(800, 600);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(0.0, 0.0, 5.0);
  camera->SetFocalPoint(2.0, 0.0, 60.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetViewAngle(60.0);
  renderer->ResetCameraClippingRange();
  window->Render(); // compile the shaders, upload the buffers
  auto* gl = vtkOpenGLRenderWindow::SafeDownCast(window);
  for (auto _ : state)
  {
    camera->Roll(0.5); // a new view each frame, the same amount of surface
    window->Render();
    if (gl)
    {
      gl->WaitForCompletion();
    }
  }
  state.counters["triangles"] = static_cast<double>(Tube()->GetNumberOfPolys());
  state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK(BM_TubeFrame)
  ->ArgName("mode")
  ->Arg(Plain)
  ->Arg(Shader)
  ->Arg(Lapped)
  ->Arg(Splotches)
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime();

BENCHMARK_MAIN();
