// The external view's trackball, driven by injected events (as VTK's TestTrackballRotate): a drag
// turns the camera by the arcball rotation, a flick keeps it turning with damped steps about the
// same axis until the step is negligible, a slow release or a press stops it.
#include "lumenOffscreenWindow.h"
#include "vtkLumenTrackballStyle.h"

#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <cmath>

namespace
{

struct Trackball
{
  Trackball()
  {
    this->Window = lumen::test::NewOffscreenWindow(400, 400);
    vtkNew<vtkSphereSource> sphere;
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(sphere->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    this->Renderer->AddActor(actor);
    this->Window->AddRenderer(this->Renderer);
    vtkCamera* camera = this->Renderer->GetActiveCamera();
    camera->SetPosition(0.0, 0.0, 10.0);
    camera->SetFocalPoint(0.0, 0.0, 0.0);
    camera->SetViewUp(0.0, 1.0, 0.0);
    this->Interactor->SetRenderWindow(this->Window);
    this->Interactor->SetInteractorStyle(this->Style);
    this->Style->SetAutoAdjustCameraClippingRange(false);
    this->Style->SetClock([this] { return this->Now; });
  }
  void Event(unsigned long event, int x, int y)
  {
    this->Interactor->SetEventInformation(x, y);
    this->Interactor->InvokeEvent(event);
  }
  void Drag(int x0, int y0, int x1, int y1)
  {
    this->Event(vtkCommand::LeftButtonPressEvent, x0, y0);
    this->Event(vtkCommand::MouseMoveEvent, x1, y1);
  }
  Eigen::Vector3d Position() const
  {
    const double* p = this->Renderer->GetActiveCamera()->GetPosition();
    return Eigen::Vector3d(p[0], p[1], p[2]);
  }

  double Now = 100.0;
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindowInteractor> Interactor;
  vtkNew<vtkLumenTrackballStyle> Style;
};

} // namespace

TEST(Trackball, DragTurnsByTheArcballRotation)
{
  Trackball t;
  t.Drag(200, 200, 240, 200); // a fifth of the sphere's radius to the right
  const double angle = std::asin(0.2);
  const Eigen::Vector3d expected(-10.0 * std::sin(angle), 0.0, 10.0 * std::cos(angle));
  EXPECT_LT((t.Position() - expected).norm(), 1e-9) << t.Position().transpose();
  const double* up = t.Renderer->GetActiveCamera()->GetViewUp();
  EXPECT_NEAR(up[1], 1.0, 1e-12);
  const double* focal = t.Renderer->GetActiveCamera()->GetFocalPoint();
  EXPECT_NEAR(focal[0] * focal[0] + focal[1] * focal[1] + focal[2] * focal[2], 0.0, 1e-20);
  // A drag up turns about the camera's x axis: the camera goes down.
  Trackball u;
  u.Drag(200, 200, 200, 240);
  EXPECT_LT(u.Position().y(), -1.0);
  EXPECT_NEAR(u.Position().x(), 0.0, 1e-9);
}

TEST(Trackball, AFlickSpinsOnWithDampedStepsAndStops)
{
  Trackball t;
  t.Style->SetDamping(0.9);
  t.Drag(200, 200, 240, 200);
  t.Event(vtkCommand::LeftButtonReleaseEvent, 240, 200); // at once: a flick
  ASSERT_TRUE(t.Style->IsSpinning());
  const double first = std::asin(0.2);
  double turned = first;
  for (int tick = 1; tick <= 3; ++tick)
  {
    ASSERT_TRUE(t.Style->Inertia());
    turned += first * std::pow(0.9, tick);
    const Eigen::Vector3d expected(-10.0 * std::sin(turned), 0.0, 10.0 * std::cos(turned));
    EXPECT_LT((t.Position() - expected).norm(), 1e-9) << "tick " << tick;
  }
  int ticks = 3;
  while (t.Style->Inertia() && ticks < 10000)
  {
    ++ticks;
  }
  EXPECT_FALSE(t.Style->IsSpinning());
  // Steps of first * 0.9^k stop once below 0.05 degrees.
  const int expectedTicks =
    static_cast<int>(std::floor(std::log(0.05 / (first * 180.0 / M_PI)) / std::log(0.9)));
  EXPECT_NEAR(ticks, expectedTicks, 1);
}

TEST(Trackball, ASlowReleaseOrAPressStopsTheSpin)
{
  Trackball t;
  t.Drag(200, 200, 240, 200);
  t.Now += 0.5; // held still for half a second
  t.Event(vtkCommand::LeftButtonReleaseEvent, 240, 200);
  EXPECT_FALSE(t.Style->IsSpinning());
  const Eigen::Vector3d before = t.Position();
  EXPECT_FALSE(t.Style->Inertia());
  EXPECT_LT((t.Position() - before).norm(), 1e-12);

  t.Drag(240, 200, 280, 200);
  t.Event(vtkCommand::LeftButtonReleaseEvent, 280, 200);
  ASSERT_TRUE(t.Style->IsSpinning());
  t.Event(vtkCommand::LeftButtonPressEvent, 280, 200);
  EXPECT_FALSE(t.Style->IsSpinning());
}

TEST(Trackball, TheWheelDollies)
{
  Trackball t;
  t.Event(vtkCommand::MouseWheelForwardEvent, 200, 200);
  EXPECT_NEAR(t.Position().z(), 10.0 / 1.1, 1e-9);
}
