// The shader mucosa texture renders (no shader compile error), is reddish, varies over the
// surface (it is a texture, not a flat colour) and goes away again. Run under xvfb-run -a.
#include "lumenError.h"
#include "lumenMucosaShader.h"
#include "lumenOffscreenWindow.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkUnsignedCharArray.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace
{

struct Stats
{
  double Red = 0.0, Green = 0.0, Spread = 0.0;
  double Detail = 0.0; // mean |red difference| between horizontal neighbours on the surface
  int Covered = 0;
};

Stats Render(vtkActor* actor)
{
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(0, 0, 0);
  vtkSmartPointer<vtkRenderWindow> window = lumen::test::NewOffscreenWindow(160, 160);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  window->Render();
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetRGBACharPixelData(0, 0, 159, 159, 1, pixels);
  Stats s;
  double sum = 0.0, sum2 = 0.0;
  for (vtkIdType i = 0; i < 160 * 160; ++i)
  {
    const unsigned char* p = pixels->GetPointer(4 * i);
    if (p[0] + p[1] + p[2] == 0)
    {
      continue;
    }
    ++s.Covered;
    s.Red += p[0];
    s.Green += p[1];
    sum += p[0];
    sum2 += double(p[0]) * p[0];
  }
  int pairs = 0;
  for (int y = 0; y < 160; ++y)
  {
    for (int x = 0; x + 1 < 160; ++x)
    {
      const unsigned char* p = pixels->GetPointer(4 * (y * 160 + x));
      const unsigned char* q = p + 4;
      if (p[0] + p[1] + p[2] > 0 && q[0] + q[1] + q[2] > 0)
      {
        s.Detail += std::abs(int(p[0]) - int(q[0]));
        ++pairs;
      }
    }
  }
  s.Detail /= std::max(1, pairs);
  if (s.Covered > 0)
  {
    s.Red /= s.Covered;
    s.Green /= s.Covered;
    s.Spread = std::sqrt(std::max(0.0, sum2 / s.Covered - (sum / s.Covered) * (sum / s.Covered)));
  }
  return s;
}

} // namespace

TEST(MucosaShader, RendersAReddishTextureAndCanBeRemoved)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(20.0);
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(64);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(1.0, 1.0, 1.0);
  actor->GetProperty()->SetAmbient(0.3);
  actor->GetProperty()->SetDiffuse(0.7);

  int errors = 0;
  vtkNew<vtkCallbackCommand> onError;
  onError->SetClientData(&errors);
  onError->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::ErrorEvent, onError);

  const Stats plain = Render(actor);
  lumen::rendering::ApplyMucosaShader(actor);
  const Stats textured = Render(actor);
  lumen::rendering::RemoveMucosaShader(actor);
  const Stats again = Render(actor);
  EXPECT_EQ(errors, 0);
  ASSERT_GT(plain.Covered, 5000);
  EXPECT_EQ(textured.Covered, plain.Covered);
  // Plain white sphere: grey. Mucosa: red dominates.
  EXPECT_LT(std::abs(plain.Red - plain.Green), 2.0);
  EXPECT_GT(textured.Red, 1.5 * textured.Green);
  // A texture, not a flat colour: much more pixel-to-pixel detail than the smooth shading.
  EXPECT_GT(textured.Detail, 1.5 * plain.Detail) << textured.Detail << " vs " << plain.Detail;
  EXPECT_NEAR(again.Red, plain.Red, 0.5);
  EXPECT_NEAR(again.Green, plain.Green, 0.5);
  EXPECT_THROW(lumen::rendering::ApplyMucosaShader(actor, { 0.0, 0.5 }), lumen::ParameterError);
  EXPECT_THROW(lumen::rendering::ApplyMucosaShader(nullptr), lumen::ParameterError);
  vtkNew<vtkActor> noMapper;
  EXPECT_THROW(lumen::rendering::ApplyMucosaShader(noMapper), lumen::ParameterError);
}
