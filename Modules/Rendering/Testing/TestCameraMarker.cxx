// The camera marker sits at the pose, opens along its view and shows its up; the mini-map shows
// the scene's model and path (no bones) from the front, and the marker inside the translucent
// model shows through it. Drawn from a picture, the mini-map looks the same and the marker
// still lands where the live one puts it.
#include "lumenCameraMarker.h"
#include "lumenCoverageTestMeshes.h"
#include "lumenError.h"
#include "lumenOffscreenWindow.h"
#include "lumenRenderWindow.h"
#include "lumenScene.h"

#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkActor2DCollection.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdlib>

using lumen::rendering::CameraMarker;
using lumen::rendering::CameraPose;

namespace
{

Eigen::Vector3d Apply(vtkMatrix4x4* matrix, const Eigen::Vector3d& x)
{
  const double in[4] = { x.x(), x.y(), x.z(), 1.0 };
  double out[4];
  matrix->MultiplyPoint(in, out);
  return { out[0], out[1], out[2] };
}

/// A scene of a straight tube (radius 10, along +x from 0 to 100) with its axis as the path.
lumen::rendering::SceneData TubeScene()
{
  lumen::rendering::SceneData data;
  data.Surface = lumen::test::MakeTube(100.0, 10.0, 51, 48);
  data.Path = lumen::test::MakeAxisPath(5.0, 95.0, 1.0);
  data.Path->GetPointData()->SetNormals(data.Path->GetPointData()->GetArray("Normal"));
  return data;
}

/// The green of the pixel under world point `x`.
double GreenAt(vtkRenderWindow* window, vtkRenderer* renderer, const Eigen::Vector3d& x)
{
  renderer->SetWorldPoint(x.x(), x.y(), x.z(), 1.0);
  renderer->WorldToDisplay();
  const double* d = renderer->GetDisplayPoint();
  vtkSmartPointer<vtkImageData> image = lumen::rendering::CaptureWindow(window);
  return image->GetScalarComponentAsDouble(
    static_cast<int>(std::lround(d[0])), static_cast<int>(std::lround(d[1])), 0, 1);
}

} // namespace

TEST(CameraMarker, SitsAtThePoseAndOpensAlongItsView)
{
  CameraMarker marker(8.0);
  EXPECT_EQ(marker.GetSize(), 8.0);
  CameraPose pose;
  pose.Position = { 10.0, -20.0, 30.0 };
  pose.Orientation =
    Eigen::Quaterniond(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, -1).normalized()));
  marker.SetPose(pose);
  vtkMatrix4x4* matrix = marker.GetActor()->GetMatrix();
  // Apex at the camera, axis along the view, the tab on the up side.
  EXPECT_LT((Apply(matrix, Eigen::Vector3d::Zero()) - pose.Position).norm(), 1e-9);
  EXPECT_LT(
    (Apply(matrix, Eigen::Vector3d(8, 0, 0)) - (pose.Position + 8.0 * pose.Direction())).norm(),
    1e-9);
  vtkPolyData* frustum = vtkPolyData::SafeDownCast(marker.GetActor()->GetMapper()->GetInput());
  ASSERT_NE(frustum, nullptr);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double tabHeight = -1e9;
  for (vtkIdType i = 0; i < frustum->GetNumberOfPoints(); ++i)
  {
    const Eigen::Vector3d world = Apply(matrix, Eigen::Vector3d(frustum->GetPoint(i)));
    const Eigen::Vector3d local = world - pose.Position;
    EXPECT_GE(local.dot(pose.Direction()), -1e-9); // all ahead of the camera
    EXPECT_LE(local.dot(pose.Direction()), 8.0 + 1e-9);
    tabHeight = std::max(tabHeight, local.dot(pose.Up()));
    sum += local;
  }
  EXPECT_NEAR(tabHeight, 1.6 * 0.6 * 8.0, 1e-9); // the tab's tip, above the frustum's top
  // The far square is centred on the axis: the points' mean leans only toward the tab.
  const Eigen::Vector3d right = pose.Direction().cross(pose.Up());
  EXPECT_NEAR(sum.dot(right), 0.0, 1e-9);
  EXPECT_GT(sum.dot(pose.Up()), 0.0);
  // Moved again: the previous pose does not stay.
  pose.Position = { -5.0, 0.0, 0.0 };
  marker.SetPose(pose);
  EXPECT_LT(
    (Apply(marker.GetActor()->GetMatrix(), Eigen::Vector3d::Zero()) - pose.Position).norm(), 1e-9);
  EXPECT_THROW(CameraMarker(0.0), lumen::ParameterError);
}

TEST(CameraMarker, MiniMapShowsModelAndPathFromTheFrontAndTheMarkerThroughTheWall)
{
  const lumen::rendering::Scene scene(TubeScene());
  auto window = lumen::test::NewOffscreenWindow(200, 200);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  lumen::rendering::ShowMiniMap(scene, renderer);
  EXPECT_EQ(renderer->GetActors()->GetNumberOfItems(), 2); // model and path
  double direction[3], up[3];
  renderer->GetActiveCamera()->GetDirectionOfProjection(direction);
  renderer->GetActiveCamera()->GetViewUp(up);
  EXPECT_NEAR(direction[1], 1.0, 1e-9); // from the front (anterior), looking posterior
  EXPECT_NEAR(up[2], 1.0, 1e-9);
  CameraPose pose;
  pose.Position = { 40.0, 0.0, 0.0 };
  CameraMarker marker(12.0);
  marker.SetPose(pose); // looking along +x
  const Eigen::Vector3d inside(46.0, 0.0, 1.0);
  window->Render();
  const double without = GreenAt(window, renderer, inside);
  renderer->AddActor(marker.GetActor());
  window->Render();
  const double with = GreenAt(window, renderer, inside);
  EXPECT_GT(with, without + 40.0) << without << " -> " << with; // yellow through the wall
}

TEST(CameraMarker, MiniMapPictureLooksLikeTheLiveMiniMapAndTheMarkerLandsOnIt)
{
  const lumen::rendering::Scene scene(TubeScene());
  constexpr int Size = 160;
  auto window = lumen::test::NewOffscreenWindow(Size, Size);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  lumen::rendering::ShowMiniMap(scene, renderer);
  const auto live = lumen::rendering::CaptureWindow(window);
  const auto picture = lumen::rendering::RenderMiniMapPicture(scene, Size, Size);
  vtkNew<vtkRenderer> over;
  lumen::rendering::ShowMiniMapPicture(scene, renderer, picture, over);
  EXPECT_FALSE(renderer->GetTexturedBackground()); // rebuilt by VTK every frame
  EXPECT_EQ(over->GetLayer(), renderer->GetLayer() + 1);
  EXPECT_EQ(over->GetActiveCamera(), renderer->GetActiveCamera());
  const auto fromPicture = lumen::rendering::CaptureWindow(window);
  ASSERT_EQ(live->GetNumberOfPoints(), fromPicture->GetNumberOfPoints());
  const auto* a = static_cast<const unsigned char*>(live->GetScalarPointer());
  const auto* b = static_cast<const unsigned char*>(fromPicture->GetScalarPointer());
  int largest = 0;
  int model = 0; // pixels brighter than the background: the model is really in the picture
  for (vtkIdType i = 0; i < 3 * live->GetNumberOfPoints(); ++i)
  {
    largest = std::max(largest, std::abs(int(a[i]) - int(b[i])));
    model += i % 3 == 0 && a[i] > 60 ? 1 : 0;
  }
  EXPECT_LE(largest, 2);
  EXPECT_GT(model, Size * Size / 50);
  for (int p = 0; p < 2; ++p) // model and path hidden: the picture shows them
  {
    EXPECT_FALSE(
      vtkActor::SafeDownCast(renderer->GetActors()->GetItemAsObject(p))->GetVisibility());
  }
  CameraPose pose;
  pose.Position = { 40.0, 0.0, 0.0 };
  CameraMarker marker(12.0);
  marker.SetPose(pose);
  const Eigen::Vector3d inside(46.0, 0.0, 1.0);
  window->Render();
  const double without = GreenAt(window, renderer, inside);
  over->AddActor(marker.GetActor());
  window->Render();
  EXPECT_GT(GreenAt(window, renderer, inside), without + 40.0);
  // The picture needs a window and a second renderer.
  vtkNew<vtkRenderer> alone;
  EXPECT_THROW(lumen::rendering::ShowMiniMapPicture(scene, alone, picture, over), lumen::Error);
  EXPECT_THROW(
    lumen::rendering::ShowMiniMapPicture(scene, renderer, picture, renderer), lumen::Error);
  // ShowMiniMap again: the live mini-map, no picture behind it.
  lumen::rendering::ShowMiniMap(scene, renderer);
  EXPECT_EQ(renderer->GetActors2D()->GetNumberOfItems(), 0);
}
