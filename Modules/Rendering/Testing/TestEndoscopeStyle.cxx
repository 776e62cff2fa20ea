// vtkLumenEndoscopeStyle by injected events (as VTK's TestTrackballRotate does): every key or
// drag moves or turns the camera by exactly its step, the wheel changes the step, VTK's own
// letter keys do not fire, the field of view and the headlight follow, and in a straight tube
// the camera stops at the clearance with a CollisionEvent and slides along the wall. Run under
// xvfb-run -a.
#include "lumenOffscreenWindow.h"
#include "lumenTubeMesh.h"
#include "vtkLumenEndoscopeStyle.h"

#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkAutoInit.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkDoubleArray.h>
#include <vtkLight.h>
#include <vtkLightCollection.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <cmath>

// The interactor's default style (replaced by the endoscope's) lives in InteractionStyle.
VTK_MODULE_INIT(vtkInteractionStyle);

namespace
{

constexpr double Pi = 3.14159265358979323846;

Eigen::Vector3d Vector(const double* v)
{
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// A window, renderer, interactor and the style, with the camera at (1, 2, 3) looking along +z
/// (focal point 10 mm ahead) with +y up, so its right is -x.
struct Scene
{
  Scene()
  {
    this->Window = lumen::test::NewOffscreenWindow(64, 64);
    this->Window->AddRenderer(this->Renderer);
    this->Interactor->SetRenderWindow(this->Window);
    this->Interactor->SetInteractorStyle(this->Style);
    this->Camera()->SetPosition(1, 2, 3);
    this->Camera()->SetFocalPoint(1, 2, 13);
    this->Camera()->SetViewUp(0, 1, 0);
    this->Collisions->SetClientData(this);
    this->Collisions->SetCallback(
      [](vtkObject*, unsigned long, void* client, void* data)
      {
        auto* self = static_cast<Scene*>(client);
        ++self->CollisionCount;
        self->LastWallDistance =
          static_cast<const lumen::rendering::MoveResult*>(data)->Wall.Distance;
      });
    this->Style->AddObserver(vtkLumenEndoscopeStyle::CollisionEvent, this->Collisions);
  }

  vtkCamera* Camera() { return this->Renderer->GetActiveCamera(); }
  Eigen::Vector3d Position() { return Vector(this->Camera()->GetPosition()); }
  Eigen::Vector3d Focal() { return Vector(this->Camera()->GetFocalPoint()); }
  Eigen::Vector3d Up() { return Vector(this->Camera()->GetViewUp()); }
  Eigen::Vector3d Direction() { return (this->Focal() - this->Position()).normalized(); }

  void Key(const char* symbol, char code = 0)
  {
    this->Interactor->SetEventInformation(32, 32, 0, 0, code, 0, symbol);
    this->Interactor->InvokeEvent(vtkCommand::KeyPressEvent);
    this->Interactor->InvokeEvent(vtkCommand::CharEvent);
  }

  void Drag(int dx, int dy)
  {
    this->Interactor->SetEventInformation(20, 20);
    this->Interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent);
    this->Interactor->SetEventInformation(20 + dx, 20 + dy);
    this->Interactor->InvokeEvent(vtkCommand::MouseMoveEvent);
    this->Interactor->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
  }

  vtkSmartPointer<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindowInteractor> Interactor;
  vtkNew<vtkLumenEndoscopeStyle> Style;
  vtkNew<vtkCallbackCommand> Collisions;
  int CollisionCount = 0;
  double LastWallDistance = -1.0;
};

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance)
{
  EXPECT_LT((actual - expected).norm(), tolerance)
    << "actual (" << actual.transpose() << "), expected (" << expected.transpose() << ")";
}

} // namespace

TEST(EndoscopeStyle, KeysMoveExactlyOneStep)
{
  Scene scene;
  scene.Key("w", 'w');
  ExpectNear(scene.Position(), { 1, 2, 4 }, 1e-12);
  ExpectNear(scene.Focal(), { 1, 2, 14 }, 1e-12);
  ExpectNear(scene.Up(), { 0, 1, 0 }, 1e-12);
  scene.Key("S", 'S');
  scene.Key("s", 's');
  ExpectNear(scene.Position(), { 1, 2, 2 }, 1e-12);
  scene.Key("d", 'd'); // right is -x
  ExpectNear(scene.Position(), { 0, 2, 2 }, 1e-12);
  ExpectNear(scene.Focal(), { 0, 2, 12 }, 1e-12);
  scene.Key("a", 'a');
  scene.Key("a", 'a');
  ExpectNear(scene.Position(), { 2, 2, 2 }, 1e-12);
  // The wheel changes the step.
  scene.Interactor->InvokeEvent(vtkCommand::MouseWheelForwardEvent);
  EXPECT_DOUBLE_EQ(scene.Style->GetStepLength(), 1.25);
  scene.Key("w", 'w');
  ExpectNear(scene.Position(), { 2, 2, 3.25 }, 1e-12);
  scene.Interactor->InvokeEvent(vtkCommand::MouseWheelBackwardEvent);
  EXPECT_DOUBLE_EQ(scene.Style->GetStepLength(), 1.0);
  EXPECT_EQ(scene.CollisionCount, 0); // no surface: no collision
}

TEST(EndoscopeStyle, ArrowsAndRollTurnExactlyOneStepAngle)
{
  Scene scene;
  const double a = scene.Style->GetStepAngle() * Pi / 180.0;
  const Eigen::Vector3d p(1, 2, 3);
  scene.Key("Left");
  ExpectNear(scene.Direction(), { std::sin(a), 0, std::cos(a) }, 1e-12); // left is +x
  ExpectNear(scene.Position(), p, 1e-12);
  EXPECT_NEAR((scene.Focal() - p).norm(), 10.0, 1e-12);
  scene.Key("Right");
  ExpectNear(scene.Direction(), { 0, 0, 1 }, 1e-12);
  scene.Key("Up");
  ExpectNear(scene.Direction(), { 0, std::sin(a), std::cos(a) }, 1e-12);
  ExpectNear(scene.Up(), { 0, std::cos(a), -std::sin(a) }, 1e-12);
  scene.Key("Down");
  ExpectNear(scene.Direction(), { 0, 0, 1 }, 1e-12);
  ExpectNear(scene.Up(), { 0, 1, 0 }, 1e-12);
  scene.Key("e", 'e'); // clockwise: the up tilts toward the right (-x)
  ExpectNear(scene.Up(), { -std::sin(a), std::cos(a), 0 }, 1e-12);
  ExpectNear(scene.Direction(), { 0, 0, 1 }, 1e-12);
  scene.Key("q", 'q');
  ExpectNear(scene.Up(), { 0, 1, 0 }, 1e-12);
}

TEST(EndoscopeStyle, DragLooksByAFixedAnglePerPixel)
{
  Scene scene;
  const double perPixel = scene.Style->GetLookAnglePerPixel() * Pi / 180.0;
  scene.Drag(10, 0); // right: turn right, toward -x
  ExpectNear(scene.Direction(), { -std::sin(10 * perPixel), 0, std::cos(10 * perPixel) }, 1e-12);
  ExpectNear(scene.Position(), { 1, 2, 3 }, 1e-12);
  scene.Drag(-10, 0);
  scene.Drag(0, 5); // up: look up
  ExpectNear(scene.Direction(), { 0, std::sin(5 * perPixel), std::cos(5 * perPixel) }, 1e-12);
  // A move without the button does nothing.
  const Eigen::Vector3d before = scene.Direction();
  scene.Interactor->SetEventInformation(50, 50);
  scene.Interactor->InvokeEvent(vtkCommand::MouseMoveEvent);
  ExpectNear(scene.Direction(), before, 1e-15);
}

TEST(EndoscopeStyle, VtkLetterKeysDoNotFire)
{
  Scene scene;
  int exits = 0;
  vtkNew<vtkCallbackCommand> exit;
  exit->SetClientData(&exits);
  exit->SetCallback(
    [](vtkObject*, unsigned long, void* client, void*) { ++*static_cast<int*>(client); });
  scene.Interactor->AddObserver(vtkCommand::ExitEvent, exit);
  for (const char* key : { "e", "q", "E", "Q" })
  {
    scene.Key(key, key[0]);
  }
  EXPECT_EQ(exits, 0);
}

TEST(EndoscopeStyle, WideFieldOfViewAndHeadlightFollowTheCamera)
{
  Scene scene;
  EXPECT_DOUBLE_EQ(scene.Style->GetFieldOfView(), 110.0);
  scene.Style->SetFieldOfView(200.0);
  EXPECT_DOUBLE_EQ(scene.Style->GetFieldOfView(), 170.0);
  scene.Style->SetFieldOfView(10.0);
  EXPECT_DOUBLE_EQ(scene.Style->GetFieldOfView(), 30.0);
  scene.Style->SetFieldOfView(110.0);
  scene.Key("w", 'w');
  EXPECT_DOUBLE_EQ(scene.Camera()->GetViewAngle(), 110.0);
  vtkLight* light = scene.Style->GetHeadlight();
  EXPECT_TRUE(scene.Renderer->GetLights()->IsItemPresent(light));
  EXPECT_TRUE(light->GetPositional());
  ExpectNear(Vector(light->GetPosition()), scene.Position(), 1e-12);
  ExpectNear(Vector(light->GetFocalPoint()), scene.Focal(), 1e-12);
  EXPECT_DOUBLE_EQ(light->GetConeAngle(), 65.0); // half of 110, plus 10
  double attenuation[3];
  light->GetAttenuationValues(attenuation);
  EXPECT_DOUBLE_EQ(attenuation[1], 0.02);
  EXPECT_DOUBLE_EQ(attenuation[2], 0.0004);
  scene.Key("Left");
  ExpectNear(Vector(light->GetFocalPoint()), scene.Focal(), 1e-12);
  scene.Style->SetFieldOfView(170.0);
  scene.Style->ApplyView(scene.Renderer);
  EXPECT_DOUBLE_EQ(light->GetConeAngle(), 89.0);
  EXPECT_DOUBLE_EQ(scene.Camera()->GetViewAngle(), 170.0);
}

TEST(EndoscopeStyle, StopsAtTheClearanceInATubeAndSlidesAlongTheWall)
{
  Scene scene;
  // A straight tube of radius 10 along z, its axis as the path with Radius 10: clearance 2 mm.
  auto tube = lumen::test::MakeTube(
    lumen::test::StraightLine({ 0, 0, 0 }, { 0, 0, 100 }), 0, 1, 101, 96, 10.0);
  vtkNew<vtkPolyData> path;
  {
    vtkNew<vtkPoints> points;
    vtkNew<vtkDoubleArray> radius;
    radius->SetName("Radius");
    for (int i = 0; i <= 100; ++i)
    {
      points->InsertNextPoint(0, 0, i);
      radius->InsertNextValue(10.0);
    }
    path->SetPoints(points);
    path->GetPointData()->AddArray(radius);
  }
  scene.Style->SetSurface(tube, path);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(tube);
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  scene.Renderer->AddActor(actor);
  // On the axis, looking at the wall along +x, up along the axis.
  scene.Camera()->SetPosition(0, 0, 50);
  scene.Camera()->SetFocalPoint(10, 0, 50);
  scene.Camera()->SetViewUp(0, 0, 1);
  const auto wallDistance = [&]
  { return scene.Style->GetCollision()->Query(scene.Position()).Distance; };
  for (int i = 0; i < 7; ++i) // the wall is about 10 mm away: 7 steps are free
  {
    scene.Key("w", 'w');
  }
  EXPECT_EQ(scene.CollisionCount, 0);
  ExpectNear(scene.Position(), { 7, 0, 50 }, 1e-12);
  for (int i = 0; i < 5; ++i)
  {
    scene.Key("w", 'w');
  }
  EXPECT_EQ(scene.CollisionCount, 5);
  EXPECT_NEAR(wallDistance(), 2.0, 1e-3);
  EXPECT_NEAR(scene.LastWallDistance, 2.0, 1e-3);
  EXPECT_NEAR(scene.Position().z(), 50.0, 1e-9);
  EXPECT_LT(scene.Position().x(), 10.0);
  // Looking 45 degrees up the axis and pushing on: the camera slides along the wall.
  const Eigen::Vector3d before = scene.Position();
  scene.Style->SetStepAngle(45.0);
  scene.Key("Up");
  scene.Key("w", 'w');
  EXPECT_EQ(scene.CollisionCount, 6);
  EXPECT_NEAR(scene.Position().z() - before.z(), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(wallDistance(), 2.0, 1e-3);
  scene.Window->Render(); // the headlight renders
}
