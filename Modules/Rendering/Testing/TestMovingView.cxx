// The fast frames of a moving camera and the still picture: inside a helical tube (a lumen that
// bends out of sight), moving frames are drawn at reduced resolution without the wall beyond the
// bends, look like the full-detail picture, and hide nothing that is in sight; the still frame
// is the full-detail picture within VTK's regression threshold. The endoscope style draws fast
// frames while its keys move the camera and the still picture when its timer fires. Run under
// xvfb-run -a.
#include "lumenOffscreenWindow.h"
#include "lumenRegressionImage.h"
#include "lumenRenderWindow.h"
#include "lumenScene.h"
#include "lumenTubeScene.h"
#include "vtkLumenEndoscopeStyle.h"
#include "vtkLumenPathCuller.h"
#include "vtkLumenReducedResolutionPass.h"

#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCullerCollection.h>
#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace
{

constexpr int Width = 240;
constexpr int Height = 200;

/// A closed tube of radius 5 mm around two turns of a helix (radius 20 mm, pitch 2 pi 15 mm),
/// 64 around (76,800 triangles in chunks of 4,000), and the path fitted to its centreline.
const lumen::rendering::Scene& HelixScene()
{
  static const lumen::rendering::Scene scene = []
  {
    const auto helix = lumen::test::Helix(20.0, 15.0);
    const double turns = 12.0;
    lumen::rendering::SceneData data;
    data.Surface = lumen::test::MakeTube(helix, 0.0, turns, 600, 64, 5.0);
    data.Path = lumen::test::HelixPath(helix, 0.3, turns - 0.3, 200);
    lumen::rendering::SceneOptions options;
    options.TrianglesPerChunk = 4000;
    return lumen::rendering::Scene(data, options);
  }();
  return scene;
}

vtkLumenPathCuller* PathCuller(vtkRenderer* renderer)
{
  renderer->GetCullers()->InitTraversal();
  while (vtkCuller* culler = renderer->GetCullers()->GetNextItem())
  {
    if (auto* path = vtkLumenPathCuller::SafeDownCast(culler))
    {
      return path;
    }
  }
  return nullptr;
}

/// Mean absolute difference of two RGB captures, in grey levels.
double MeanDifference(vtkImageData* a, vtkImageData* b)
{
  const auto* pa = static_cast<const unsigned char*>(a->GetScalarPointer());
  const auto* pb = static_cast<const unsigned char*>(b->GetScalarPointer());
  const size_t n = static_cast<size_t>(a->GetNumberOfPoints()) * a->GetNumberOfScalarComponents();
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i)
  {
    sum += std::abs(static_cast<int>(pa[i]) - static_cast<int>(pb[i]));
  }
  return n ? sum / n : 0.0;
}

std::string TempPng(const std::string& name)
{
  const auto folder = std::filesystem::temp_directory_path() / "lumen-rendering-test";
  std::filesystem::create_directories(folder);
  return (folder / name).string();
}

/// An interactor whose timers the test fires by hand (no event loop runs here).
class ManualTimerInteractor : public vtkRenderWindowInteractor
{
public:
  static ManualTimerInteractor* New();
  vtkTypeMacro(ManualTimerInteractor, vtkRenderWindowInteractor);
  int LastTimer = 0;
  unsigned long LastDuration = 0;

protected:
  int InternalCreateTimer(int timerId, int, unsigned long duration) override
  {
    this->LastTimer = timerId;
    this->LastDuration = duration;
    return timerId;
  }
  int InternalDestroyTimer(int) override { return 1; }
};
vtkStandardNewMacro(ManualTimerInteractor);

} // namespace

TEST(MovingView, StillFrameIsTheFullDetailPictureAndMovingFramesLookLikeIt)
{
  const lumen::rendering::Scene& scene = HelixScene();
  auto window = lumen::test::NewOffscreenWindow(Width, Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.Show(lumen::rendering::View::Internal, renderer, 0.3 * scene.GetPathLength());
  EXPECT_FALSE(lumen::rendering::IsMoving(renderer));
  window->Render();
  const std::string full = TempPng("MovingView-full.png");
  lumen::test::WriteWindowPng(window, full);
  const auto fullImage = lumen::rendering::CaptureWindow(window);

  scene.SetMoving(renderer, true);
  EXPECT_TRUE(lumen::rendering::IsMoving(renderer));
  window->Render();
  const auto moving = lumen::rendering::CaptureWindow(window);
  ASSERT_NE(PathCuller(renderer), nullptr);
  EXPECT_GT(PathCuller(renderer)->GetNumberOfCulled(), 0) << "the turns beyond sight are culled";
  // Half the resolution, scaled up: the same picture, softer at the edges of the texture.
  const double difference = MeanDifference(fullImage, moving);
  std::cout << "moving frame against the full-detail one: mean difference " << difference
            << " grey levels\n";
  EXPECT_LT(difference, 6.0);
  EXPECT_GT(difference, 0.0) << "the moving frame is drawn at reduced resolution";

  scene.SetMoving(renderer, false);
  EXPECT_FALSE(lumen::rendering::IsMoving(renderer));
  window->Render();
  EXPECT_EQ(lumen::test::CompareWithBaseline(window, full), vtkTesting::PASSED);
  EXPECT_EQ(PathCuller(renderer)->GetNumberOfCulled(), 0) << "a still frame is drawn whole";
}

TEST(MovingView, PathCullerHidesNothingInSight)
{
  // Along the path, a moving frame with the culler and one without it are the same picture.
  const lumen::rendering::Scene& scene = HelixScene();
  auto window = lumen::test::NewOffscreenWindow(Width, Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  int culled = 0;
  for (double fraction : { 0.05, 0.3, 0.55, 0.8, 0.95 })
  {
    scene.Show(lumen::rendering::View::Internal, renderer, fraction * scene.GetPathLength());
    scene.SetMoving(renderer, true);
    window->Render();
    culled += PathCuller(renderer)->GetNumberOfCulled();
    const std::string withCuller = TempPng("MovingView-culled.png");
    lumen::test::WriteWindowPng(window, withCuller);
    renderer->RemoveCuller(PathCuller(renderer));
    window->Render();
    EXPECT_EQ(lumen::test::CompareWithBaseline(window, withCuller), vtkTesting::PASSED)
      << "at " << fraction << " of the path";
  }
  EXPECT_GT(culled, 0);
}

TEST(MovingView, EndoscopeStyleIsFastWhileMovingAndStillAfterItsTimer)
{
  const lumen::rendering::Scene& scene = HelixScene();
  auto window = lumen::test::NewOffscreenWindow(Width, Height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  scene.Show(lumen::rendering::View::Internal, renderer, 0.5 * scene.GetPathLength());
  vtkNew<ManualTimerInteractor> interactor;
  interactor->SetRenderWindow(window);
  vtkNew<vtkLumenEndoscopeStyle> style;
  interactor->SetInteractorStyle(style);
  style->ApplyView(renderer);
  EXPECT_FALSE(lumen::rendering::IsMoving(renderer)) << "ApplyView places, it does not move";
  EXPECT_EQ(interactor->LastTimer, 0) << "ApplyView arms no still timer";
  interactor->SetEventInformation(Width / 2, Height / 2, 0, 0, 'w', 0, "w");
  interactor->InvokeEvent(vtkCommand::KeyPressEvent);
  EXPECT_TRUE(lumen::rendering::IsMoving(renderer));
  EXPECT_EQ(interactor->LastDuration, static_cast<unsigned long>(style->GetStillDelay()));
  const auto moving = lumen::rendering::CaptureWindow(window);

  // An unrelated timer leaves the fast frame; the style's own draws the still picture.
  int other = interactor->LastTimer + 1000;
  interactor->InvokeEvent(vtkCommand::TimerEvent, &other);
  EXPECT_TRUE(lumen::rendering::IsMoving(renderer));
  int timer = interactor->LastTimer;
  interactor->InvokeEvent(vtkCommand::TimerEvent, &timer);
  EXPECT_FALSE(lumen::rendering::IsMoving(renderer));
  const std::string still = TempPng("MovingView-still.png");
  lumen::test::WriteWindowPng(window, still);
  EXPECT_GT(MeanDifference(moving, lumen::rendering::CaptureWindow(window)), 0.0);

  // The still picture is the full-detail one of the same pose.
  window->Render();
  EXPECT_EQ(lumen::test::CompareWithBaseline(window, still), vtkTesting::PASSED);

  // Without fast frames every frame is full.
  style->FastWhileMovingOff();
  interactor->InvokeEvent(vtkCommand::KeyPressEvent);
  EXPECT_FALSE(lumen::rendering::IsMoving(renderer));
}
