#include "vtkLumenEndoscopeStyle.h"

#include "vtkLumenReducedResolutionPass.h"

#include <Eigen/Geometry>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkLightCollection.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkLumenEndoscopeStyle);

namespace
{

constexpr double DegreesToRadians = 3.14159265358979323846 / 180.0;

struct CameraFrame
{
  Eigen::Vector3d Position;
  Eigen::Vector3d Direction; ///< unit, toward the focal point
  Eigen::Vector3d Up;        ///< unit, orthogonal to Direction
  double Distance;           ///< to the focal point
};

CameraFrame FrameOf(vtkCamera* camera)
{
  CameraFrame frame;
  Eigen::Vector3d focal;
  camera->GetPosition(frame.Position.data());
  camera->GetFocalPoint(focal.data());
  camera->GetViewUp(frame.Up.data());
  frame.Distance = (focal - frame.Position).norm();
  frame.Direction = (focal - frame.Position) / frame.Distance;
  frame.Up = (frame.Up - frame.Up.dot(frame.Direction) * frame.Direction).normalized();
  return frame;
}

bool IsMovementLetter(char c)
{
  const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower == 'w' || lower == 's' || lower == 'a' || lower == 'd' || lower == 'q' ||
    lower == 'e';
}

} // namespace

vtkLumenEndoscopeStyle::vtkLumenEndoscopeStyle()
{
  this->Headlight->SetLightTypeToSceneLight();
  this->Headlight->SetPositional(true);
  this->Headlight->SetAttenuationValues(1.0, 0.02, 0.0004);
  this->Headlight->SetColor(1.0, 1.0, 1.0);
  this->Headlight->SetIntensity(1.0);
}

vtkLumenEndoscopeStyle::~vtkLumenEndoscopeStyle()
{
  if (this->TimerInteractor)
  {
    if (this->StillTimer)
    {
      this->TimerInteractor->DestroyTimer(this->StillTimer);
    }
    this->TimerInteractor->RemoveObserver(this->TimerObserver);
  }
}

void vtkLumenEndoscopeStyle::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "StepLength: " << this->StepLength << "\n";
  os << indent << "StepAngle: " << this->StepAngle << "\n";
  os << indent << "LookAnglePerPixel: " << this->LookAnglePerPixel << "\n";
  os << indent << "SpeedFactor: " << this->SpeedFactor << "\n";
  os << indent << "FieldOfView: " << this->FieldOfView << "\n";
  os << indent << "ConeMargin: " << this->ConeMargin << "\n";
  os << indent << "FastWhileMoving: " << this->FastWhileMoving << "\n";
  os << indent << "AutoClippingRange: " << this->AutoClippingRange << "\n";
  os << indent << "StillDelay: " << this->StillDelay << "\n";
  os << indent << "MovingResolutionFactor: " << this->MovingResolutionFactor << "\n";
  os << indent << "StillTimer: " << this->StillTimer << "\n";
  os << indent << "Collision: " << (this->Collision ? "on" : "off") << "\n";
  os << indent << "Looking: " << this->Looking << "\n";
  os << indent << "LastPosition: " << this->LastPosition[0] << ", " << this->LastPosition[1]
     << "\n";
  os << indent << "Headlight:\n";
  this->Headlight->PrintSelf(os, indent.GetNextIndent());
}

void vtkLumenEndoscopeStyle::SetSurface(
  vtkPolyData* surface, vtkPolyData* path, const lumen::rendering::CollisionParameters& parameters)
{
  this->Collision = surface
    ? std::make_shared<lumen::rendering::WallCollision>(surface, path, parameters)
    : nullptr;
  this->Modified();
}

void vtkLumenEndoscopeStyle::ApplyView(vtkRenderer* renderer)
{
  this->SetCurrentRenderer(renderer);
  this->ApplyCamera();
}

vtkCamera* vtkLumenEndoscopeStyle::EventCamera()
{
  if (!this->Interactor)
  {
    return nullptr;
  }
  const int* position = this->Interactor->GetEventPosition();
  this->FindPokedRenderer(position[0], position[1]);
  return this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr;
}

void vtkLumenEndoscopeStyle::Translate(const Eigen::Vector3d& delta)
{
  vtkCamera* camera = this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr;
  if (!camera)
  {
    return;
  }
  const CameraFrame frame = FrameOf(camera);
  Eigen::Vector3d position = frame.Position + delta;
  if (this->Collision)
  {
    const lumen::rendering::MoveResult result =
      this->Collision->Move(frame.Position, frame.Position + delta);
    position = result.Position;
    if (result.Collided)
    {
      this->InvokeEvent(CollisionEvent, const_cast<lumen::rendering::MoveResult*>(&result));
    }
  }
  const Eigen::Vector3d focal = position + frame.Distance * frame.Direction;
  camera->SetPosition(position.data());
  camera->SetFocalPoint(focal.data());
  camera->SetViewUp(frame.Up.data());
}

void vtkLumenEndoscopeStyle::Rotate(const Eigen::Vector3d& axis, double degrees)
{
  vtkCamera* camera = this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr;
  if (!camera)
  {
    return;
  }
  const CameraFrame frame = FrameOf(camera);
  const Eigen::AngleAxisd rotation(degrees * DegreesToRadians, axis);
  const Eigen::Vector3d direction = rotation * frame.Direction;
  const Eigen::Vector3d up = rotation * frame.Up;
  const Eigen::Vector3d focal = frame.Position + frame.Distance * direction;
  camera->SetFocalPoint(focal.data());
  camera->SetViewUp(up.data());
}

void vtkLumenEndoscopeStyle::MoveForward(double distance)
{
  if (vtkCamera* camera =
        this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr)
  {
    this->Translate(distance * FrameOf(camera).Direction);
  }
}

void vtkLumenEndoscopeStyle::MoveRight(double distance)
{
  if (vtkCamera* camera =
        this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr)
  {
    const CameraFrame frame = FrameOf(camera);
    this->Translate(distance * frame.Direction.cross(frame.Up).normalized());
  }
}

void vtkLumenEndoscopeStyle::Yaw(double degrees)
{
  if (vtkCamera* camera =
        this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr)
  {
    this->Rotate(FrameOf(camera).Up, degrees);
  }
}

void vtkLumenEndoscopeStyle::Pitch(double degrees)
{
  if (vtkCamera* camera =
        this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr)
  {
    const CameraFrame frame = FrameOf(camera);
    this->Rotate(frame.Direction.cross(frame.Up).normalized(), degrees);
  }
}

void vtkLumenEndoscopeStyle::Roll(double degrees)
{
  if (vtkCamera* camera =
        this->CurrentRenderer ? this->CurrentRenderer->GetActiveCamera() : nullptr)
  {
    this->Rotate(FrameOf(camera).Direction, degrees);
  }
}

void vtkLumenEndoscopeStyle::Finish()
{
  vtkRenderer* renderer = this->CurrentRenderer;
  if (!renderer)
  {
    return;
  }
  this->ApplyCamera();
  if (this->Interactor)
  {
    lumen::rendering::SetMoving(
      renderer, this->FastWhileMoving && this->ArmStillTimer(), this->MovingResolutionFactor);
    this->Interactor->Render();
  }
}

void vtkLumenEndoscopeStyle::ApplyCamera()
{
  vtkRenderer* renderer = this->CurrentRenderer;
  if (!renderer)
  {
    return;
  }
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetViewAngle(this->FieldOfView);
  this->Headlight->SetPosition(camera->GetPosition());
  this->Headlight->SetFocalPoint(camera->GetFocalPoint());
  this->Headlight->SetConeAngle(std::min(89.0, 0.5 * this->FieldOfView + this->ConeMargin));
  if (!renderer->GetLights()->IsItemPresent(this->Headlight))
  {
    renderer->AddLight(this->Headlight);
  }
  if (this->AutoClippingRange)
  {
    renderer->ResetCameraClippingRange();
  }
}

bool vtkLumenEndoscopeStyle::ArmStillTimer()
{
  vtkRenderWindowInteractor* interactor = this->Interactor;
  if (this->TimerInteractor != interactor)
  {
    if (this->TimerInteractor)
    {
      this->TimerInteractor->RemoveObserver(this->TimerObserver);
    }
    vtkNew<vtkCallbackCommand> callback;
    callback->SetCallback(&vtkLumenEndoscopeStyle::OnStillTimer);
    callback->SetClientData(this);
    this->TimerObserver = interactor->AddObserver(vtkCommand::TimerEvent, callback);
    this->TimerInteractor = interactor;
    this->StillTimer = 0;
  }
  if (this->StillTimer)
  {
    interactor->DestroyTimer(this->StillTimer);
  }
  this->StillTimer = interactor->CreateOneShotTimer(static_cast<unsigned long>(this->StillDelay));
  return this->StillTimer != 0;
}

void vtkLumenEndoscopeStyle::OnStillTimer(vtkObject*, unsigned long, void* client, void* data)
{
  auto* self = static_cast<vtkLumenEndoscopeStyle*>(client);
  if (data && self->StillTimer != 0 && *static_cast<int*>(data) == self->StillTimer)
  {
    self->StillTimer = 0; // a one-shot timer is gone once it fired
    self->RenderStill();
  }
}

void vtkLumenEndoscopeStyle::RenderStill()
{
  if (this->StillTimer && this->TimerInteractor)
  {
    this->TimerInteractor->DestroyTimer(this->StillTimer);
    this->StillTimer = 0;
  }
  if (this->CurrentRenderer && lumen::rendering::IsMoving(this->CurrentRenderer))
  {
    lumen::rendering::SetMoving(this->CurrentRenderer, false);
    if (this->Interactor)
    {
      this->Interactor->Render();
    }
  }
}

void vtkLumenEndoscopeStyle::OnKeyPress()
{
  const char* symbol = this->Interactor ? this->Interactor->GetKeySym() : nullptr;
  if (!symbol || !this->EventCamera())
  {
    return;
  }
  std::string key = symbol;
  if (key.size() == 1)
  {
    key[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(key[0])));
  }
  if (key == "w")
  {
    this->MoveForward(this->StepLength);
  }
  else if (key == "s")
  {
    this->MoveForward(-this->StepLength);
  }
  else if (key == "a")
  {
    this->MoveRight(-this->StepLength);
  }
  else if (key == "d")
  {
    this->MoveRight(this->StepLength);
  }
  else if (key == "Left")
  {
    this->Yaw(this->StepAngle);
  }
  else if (key == "Right")
  {
    this->Yaw(-this->StepAngle);
  }
  else if (key == "Up")
  {
    this->Pitch(this->StepAngle);
  }
  else if (key == "Down")
  {
    this->Pitch(-this->StepAngle);
  }
  else if (key == "q")
  {
    this->Roll(-this->StepAngle);
  }
  else if (key == "e")
  {
    this->Roll(this->StepAngle);
  }
  else
  {
    this->Superclass::OnKeyPress();
    return;
  }
  this->Finish();
}

void vtkLumenEndoscopeStyle::OnChar()
{
  if (this->Interactor && IsMovementLetter(this->Interactor->GetKeyCode()))
  {
    return; // handled on KeyPressEvent
  }
  this->Superclass::OnChar();
}

void vtkLumenEndoscopeStyle::OnLeftButtonDown()
{
  if (!this->EventCamera())
  {
    return;
  }
  this->Looking = true;
  this->Interactor->GetEventPosition(this->LastPosition);
}

void vtkLumenEndoscopeStyle::OnLeftButtonUp()
{
  this->Looking = false;
}

void vtkLumenEndoscopeStyle::OnMouseMove()
{
  if (!this->Looking || !this->CurrentRenderer)
  {
    return;
  }
  int position[2];
  this->Interactor->GetEventPosition(position);
  const int dx = position[0] - this->LastPosition[0];
  const int dy = position[1] - this->LastPosition[1];
  this->LastPosition[0] = position[0];
  this->LastPosition[1] = position[1];
  // Dragging right turns right, dragging up looks up: the view follows the hand.
  this->Yaw(-dx * this->LookAnglePerPixel);
  this->Pitch(dy * this->LookAnglePerPixel);
  this->Finish();
}

void vtkLumenEndoscopeStyle::OnMouseWheelForward()
{
  this->SetStepLength(this->StepLength * this->SpeedFactor);
}

void vtkLumenEndoscopeStyle::OnMouseWheelBackward()
{
  this->SetStepLength(this->StepLength / this->SpeedFactor);
}
