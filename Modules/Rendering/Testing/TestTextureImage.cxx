// Rendering regression test: an organ-like tube (bent, with haustra-like folds) drawn with the
// lapped texture with splotches (left) and with the shader mucosa texture (right), compared with
// the baseline image Testing/Data/Baseline/TextureLappedVsShader.png by vtkTesting (VTK's
// regression image comparison). Run under `xvfb-run -a`.
//
// Regenerate the baseline (after an intended change of the rendering):
//   LUMEN_REGENERATE_BASELINES=1 xvfb-run -a lumenRenderingTests --gtest_filter='TextureImage.*'
// Write the README's larger image of the same scene:
//   LUMEN_TEXTURE_README_IMAGE=texture-lapped-vs-shader.png xvfb-run -a lumenRenderingTests
//     --gtest_filter='TextureImage.*'   (one command line)
#include "lumenLappedTextureActors.h"
#include "lumenMucosaShader.h"
#include "lumenMucosaTexture.h"
#include "lumenOffscreenWindow.h"
#include "lumenRegressionImage.h"
#include "vtkLumenLappedTexture.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkImageData.h>
#include <vtkLight.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTesting.h>
#include <vtkWindowToImageFilter.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#ifndef LUMEN_BASELINE_DIR
#error "LUMEN_BASELINE_DIR must name Testing/Data/Baseline"
#endif

namespace
{

// A bent tube, radius 10 mm with folds every 12 mm, 120 mm long, open at both ends.
vtkSmartPointer<vtkPolyData> MakeOrganTube(int around = 96, int along = 240)
{
  vtkNew<vtkPoints> points;
  for (int j = 0; j <= along; ++j)
  {
    const double s = 120.0 * j / along;
    const double bend = 0.012; // 1 / mm: a quarter turn over the length
    const double phi = bend * s;
    // Centre line on an arc in the x-z plane, frame (normal, binormal) around it.
    const double cx = (1.0 - std::cos(phi)) / bend, cz = std::sin(phi) / bend;
    const double nx = std::cos(phi), nz = -std::sin(phi);
    const double r = 10.0 * (1.0 - 0.12 * std::pow(std::cos(M_PI * s / 12.0), 8.0));
    for (int i = 0; i < around; ++i)
    {
      const double a = 2.0 * M_PI * i / around;
      points->InsertNextPoint(
        cx + r * std::cos(a) * nx, r * std::sin(a), cz + r * std::cos(a) * nz);
    }
  }
  vtkNew<vtkCellArray> polys;
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const vtkIdType a = j * around + i, b = j * around + (i + 1) % around;
      const vtkIdType t0[3] = { a, b, b + around };
      const vtkIdType t1[3] = { a, b + around, a + around };
      polys->InsertNextCell(3, t0);
      polys->InsertNextCell(3, t1);
    }
  }
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOff();
  normals->Update();
  return normals->GetOutput();
}

void Style(vtkActor* actor)
{
  actor->GetProperty()->SetAmbient(0.25);
  actor->GetProperty()->SetDiffuse(0.8);
  actor->GetProperty()->SetSpecular(0.15);
  actor->GetProperty()->SetSpecularPower(20.0);
}

void SetCamera(vtkRenderer* renderer)
{
  // From the side of the arc, a little above it, framing the whole tube.
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(30.0, 0.0, 50.0);
  camera->SetPosition(66.0, 110.0, 62.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCamera();
  camera->SetFocalPoint(30.0, 0.0, 50.0);
  camera->Zoom(2.1);
  renderer->ResetCameraClippingRange();
}

// Left: the lapped texture (with splotches or without); right: the shader texture.
vtkSmartPointer<vtkRenderWindow> RenderScene(
  int width, int height, bool splotches = true, bool shader = true)
{
  auto tube = MakeOrganTube();
  auto texture = lumen::texture::GenerateMucosaTexture({});
  vtkNew<vtkLumenLappedTexture> lapped;
  lapped->SetInputData(tube);
  lapped->SetPatchSize(16.0);
  lapped->SetTexelsPerMm(24.0);
  if (splotches)
  {
    texture = lumen::rendering::CombineTextureAndMask(
      texture, lumen::texture::GenerateSplotchMask(512, 0.75, 1));
    lapped->SetAlphaMask(texture);
  }
  lapped->Update();
  auto window = lumen::test::NewOffscreenWindow(width, height);
  vtkNew<vtkRenderer> left, right;
  left->SetViewport(0.0, 0.0, 0.5, 1.0);
  right->SetViewport(0.5, 0.0, 1.0, 1.0);
  for (vtkRenderer* r : { left.Get(), right.Get() })
  {
    r->SetBackground(0.08, 0.08, 0.1);
    r->SetBackground2(0.22, 0.22, 0.26);
    r->GradientBackgroundOn();
    window->AddRenderer(r);
  }
  for (auto& actor : lumen::rendering::MakeLappedTextureActors(lapped->GetOutput(), texture))
  {
    Style(actor);
    left->AddActor(actor);
  }
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(tube);
  vtkNew<vtkActor> shaded;
  shaded->SetMapper(mapper);
  shaded->GetProperty()->SetColor(1.0, 1.0, 1.0);
  Style(shaded);
  if (shader)
  {
    lumen::rendering::ApplyMucosaShader(shaded);
  }
  right->AddActor(shaded);
  SetCamera(left);
  SetCamera(right);
  window->Render();
  return window;
}

} // namespace

TEST(TextureImage, LappedWithSplotchesAndShaderMatchTheBaseline)
{
  const std::string baseline = std::string(LUMEN_BASELINE_DIR) + "/TextureLappedVsShader.png";
  if (const char* readme = std::getenv("LUMEN_TEXTURE_README_IMAGE"))
  {
    lumen::test::WriteWindowPng(RenderScene(1200, 560), readme);
  }
  auto window = RenderScene(480, 240);
  if (std::getenv("LUMEN_REGENERATE_BASELINES"))
  {
    lumen::test::WriteWindowPng(window, baseline);
    std::cout << "wrote baseline " << baseline << "\n";
  }
  ASSERT_TRUE(std::filesystem::exists(baseline))
    << baseline << " is missing: regenerate it with LUMEN_REGENERATE_BASELINES=1";
  EXPECT_EQ(lumen::test::CompareWithBaseline(window, baseline), vtkTesting::PASSED);
  // The comparison can fail: the same scene with a plain white tube on the right.
  auto plain = RenderScene(480, 240, true, false);
  EXPECT_EQ(lumen::test::CompareWithBaseline(plain, baseline), vtkTesting::FAILED);
}
