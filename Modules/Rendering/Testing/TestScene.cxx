// The scene of a run and its views: regression images of every view of the small phantom's run
// against PNG baselines (vtkTesting, VTK's threshold), the camera on the path's frames, and the
// errors for input that cannot be drawn.
#include "lumenError.h"
#include "lumenOffscreenWindow.h"
#include "lumenPipeline.h"
#include "lumenRegressionImage.h"
#include "lumenRenderWindow.h"
#include "lumenRunViews.h"
#include "lumenScene.h"
#include "lumenSceneExport.h"

#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTesting.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <filesystem>
#include <iostream>

using namespace lumen;
using lumen::rendering::View;

namespace
{

/// The small phantom's run, made once for the tests.
const pipeline::RunResult& SmallRun()
{
  static const pipeline::RunResult result = []
  {
    pipeline::RunParameters parameters;
    return pipeline::ExecuteRun(parameters);
  }();
  return result;
}

const rendering::Scene& SmallScene()
{
  static const rendering::Scene scene(rendering::SceneFromRun(SmallRun()));
  return scene;
}

vtkSmartPointer<vtkRenderWindow> Render(View view, double fraction)
{
  auto window = test::NewOffscreenWindow(320, 240);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  const rendering::Scene& scene = SmallScene();
  scene.Show(view, renderer, fraction * scene.GetPathLength());
  window->Render();
  return window;
}

} // namespace

TEST(Scene, EveryViewMatchesItsBaseline)
{
  for (View view : { View::Model, View::External, View::Internal, View::Walk })
  {
    const std::string baseline =
      std::string(LUMEN_BASELINE_DIR) + "/Scene-" + rendering::ViewName(view) + ".png";
    auto window = Render(view, rendering::RunViewFraction);
    if (std::getenv("LUMEN_REGENERATE_BASELINES"))
    {
      lumen::test::WriteWindowPng(window, baseline);
      std::cout << "wrote baseline " << baseline << "\n";
    }
    ASSERT_TRUE(std::filesystem::exists(baseline))
      << baseline << " is missing: regenerate it with LUMEN_REGENERATE_BASELINES=1";
    EXPECT_EQ(lumen::test::CompareWithBaseline(window, baseline), vtkTesting::PASSED)
      << rendering::ViewName(view);
  }
  // The comparison can fail: the external view without its bones is not the baseline's.
  rendering::SceneData data = rendering::SceneFromRun(SmallRun());
  data.Volume = nullptr;
  const rendering::Scene noBones(data);
  auto window = test::NewOffscreenWindow(320, 240);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  noBones.Show(View::External, renderer);
  window->Render();
  EXPECT_EQ(lumen::test::CompareWithBaseline(
              window, std::string(LUMEN_BASELINE_DIR) + "/Scene-external.png"),
    vtkTesting::FAILED);
}

TEST(Scene, TheEndoscopeSitsOnThePathsFrames)
{
  const rendering::Scene& scene = SmallScene();
  vtkPolyData* path = SmallRun().Path.Path;
  vtkDataArray* arc = path->GetPointData()->GetArray("ArcLength");
  vtkDataArray* tangent = path->GetPointData()->GetArray("Tangent");
  vtkDataArray* normal = path->GetPointData()->GetNormals();
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); i += 37)
  {
    const rendering::CameraPose pose = scene.PathPose(arc->GetComponent(i, 0));
    double x[3], t[3], n[3];
    path->GetPoint(i, x);
    tangent->GetTuple(i, t);
    normal->GetTuple(i, n);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(pose.Position[k], x[k], 1e-9);
      EXPECT_NEAR(pose.Direction()[k], t[k], 1e-6);
      EXPECT_NEAR(pose.Up()[k], n[k], 1e-6);
    }
  }
  vtkNew<vtkRenderer> renderer;
  scene.Show(View::Walk, renderer, 0.0);
  double direction[3], first[3];
  renderer->GetActiveCamera()->GetDirectionOfProjection(direction);
  tangent->GetTuple(0, first);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(direction[k], first[k], 1e-6);
  }
  EXPECT_NEAR(renderer->GetActiveCamera()->GetViewAngle(), 110.0, 1e-12);
  EXPECT_THROW(scene.PathPose(-1.0), ParameterError);
  EXPECT_THROW(scene.PathPose(scene.GetPathLength() + 1.0), ParameterError);
}

TEST(Scene, InputThatCannotBeDrawnIsAnError)
{
  const pipeline::RunResult& run = SmallRun();
  rendering::SceneData data = rendering::SceneFromRun(run);
  // A path moved 80 mm to the side lies outside the surface.
  vtkNew<vtkTransform> shift;
  shift->Translate(80.0, 0.0, 0.0);
  vtkNew<vtkTransformPolyDataFilter> moved;
  moved->SetInputData(run.Path.Path);
  moved->SetTransform(shift);
  moved->Update();
  data.Path = moved->GetOutput();
  try
  {
    rendering::Scene scene(data);
    FAIL() << "a path outside the surface was accepted";
  }
  catch (const Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("not inside the surface"), std::string::npos) << e.what();
  }
  data = rendering::SceneFromRun(run);
  data.Texture = nullptr;
  EXPECT_THROW(rendering::Scene{ data }, Error);
  data = rendering::SceneFromRun(run);
  data.Surface = vtkSmartPointer<vtkPolyData>::New();
  EXPECT_THROW(rendering::Scene{ data }, Error);
  rendering::SceneOptions options;
  options.FieldOfView = 175.0;
  EXPECT_THROW(rendering::Scene(rendering::SceneFromRun(run), options), ParameterError);
  // Bones come from a CT only: none from the mask.
  EXPECT_EQ(rendering::ExtractBones(run.Segmentation.Mask, 250.0, 1000), nullptr);
  EXPECT_NE(rendering::ExtractBones(run.Volume, 250.0, 1000), nullptr);
}

TEST(Scene, WalkThroughVideoIsWrittenWholeOrNotAtAll)
{
  const rendering::Scene& scene = SmallScene();
  const auto folder = std::filesystem::temp_directory_path() / "lumen-scene-video";
  std::filesystem::remove_all(folder);
  rendering::VideoParameters video;
  video.Frames = 12;
  video.Width = 160;
  video.Height = 120;
  rendering::WriteWalkThroughVideo(scene, video, folder / "walk.ogv");
  EXPECT_GT(std::filesystem::file_size(folder / "walk.ogv"), 1000u);
  auto cancel = std::make_shared<std::atomic<bool>>(true);
  EXPECT_THROW(rendering::WriteWalkThroughVideo(scene, video, folder / "cancelled.ogv",
                 Progress([](double, const std::string&) {}, cancel)),
    CancelledError);
  EXPECT_FALSE(std::filesystem::exists(folder / "cancelled.ogv"));
  video.Width = 161;
  EXPECT_THROW(rendering::WriteWalkThroughVideo(scene, video, folder / "odd.ogv"), ParameterError);
  std::filesystem::remove_all(folder);
}
