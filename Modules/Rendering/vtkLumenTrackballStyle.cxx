#include "vtkLumenTrackballStyle.h"

#include <vtkCamera.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <chrono>
#include <cmath>

vtkStandardNewMacro(vtkLumenTrackballStyle);

namespace
{
Eigen::Vector3d ToEigen(const double v[3])
{
  return Eigen::Vector3d(v[0], v[1], v[2]);
}
} // namespace

vtkLumenTrackballStyle::vtkLumenTrackballStyle()
  : Clock(
      []
      {
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
      })
{
}

void vtkLumenTrackballStyle::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Damping: " << this->Damping << "\n";
  os << indent << "MinimumStepAngle: " << this->MinimumStepAngle << "\n";
  os << indent << "FlickTime: " << this->FlickTime << "\n";
  os << indent << "TickMilliseconds: " << this->TickMilliseconds << "\n";
  os << indent << "Spinning: " << this->Spinning << "\n";
}

Eigen::Vector3d vtkLumenTrackballStyle::SpherePoint(int x, int y) const
{
  // The sphere fills the smaller side of the window; outside it, the point on its rim.
  const int* size = this->Interactor->GetRenderWindow()->GetSize();
  const double radius = 0.5 * std::max(1, std::min(size[0], size[1]));
  const double px = (x - 0.5 * size[0]) / radius;
  const double py = (y - 0.5 * size[1]) / radius;
  const double r2 = px * px + py * py;
  if (r2 >= 1.0)
  {
    return Eigen::Vector3d(px, py, 0.0).normalized();
  }
  return Eigen::Vector3d(px, py, std::sqrt(1.0 - r2));
}

void vtkLumenTrackballStyle::Turn(const Eigen::Quaterniond& rotation)
{
  vtkRenderer* renderer = this->CurrentRenderer;
  if (!renderer)
  {
    return;
  }
  vtkCamera* camera = renderer->GetActiveCamera();
  const Eigen::Vector3d focal = ToEigen(camera->GetFocalPoint());
  const Eigen::Vector3d position = ToEigen(camera->GetPosition());
  const Eigen::Vector3d up = ToEigen(camera->GetViewUp()).normalized();
  // Camera axes: x right, y up, z towards the viewer (from the focal point to the camera).
  const Eigen::Vector3d z = (position - focal).normalized();
  const Eigen::Vector3d x = up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d axes;
  axes << x, y, z;
  // Turning the model by R is turning the camera by R^-1 about the focal point.
  const Eigen::Matrix3d world = axes * rotation.conjugate().toRotationMatrix() * axes.transpose();
  const Eigen::Vector3d newPosition = focal + world * (position - focal);
  const Eigen::Vector3d newUp = world * up;
  camera->SetPosition(newPosition.data());
  camera->SetViewUp(newUp.data());
  camera->OrthogonalizeViewUp();
  if (this->AutoAdjustCameraClippingRange)
  {
    renderer->ResetCameraClippingRange();
  }
  if (this->Interactor->GetLightFollowCamera())
  {
    renderer->UpdateLightsGeometryToFollowCamera();
  }
}

void vtkLumenTrackballStyle::Dolly(double factor)
{
  if (!this->CurrentRenderer)
  {
    return;
  }
  this->CurrentRenderer->GetActiveCamera()->Dolly(factor);
  if (this->AutoAdjustCameraClippingRange)
  {
    this->CurrentRenderer->ResetCameraClippingRange();
  }
  this->Interactor->Render();
}

void vtkLumenTrackballStyle::OnLeftButtonDown()
{
  const int* p = this->Interactor->GetEventPosition();
  this->FindPokedRenderer(p[0], p[1]);
  if (!this->CurrentRenderer)
  {
    return;
  }
  this->StopSpin();
  this->Dragging = true;
  this->LastPoint = this->SpherePoint(p[0], p[1]);
  this->Step = Eigen::Quaterniond::Identity();
  this->LastStepTime = this->Clock();
}

void vtkLumenTrackballStyle::OnMouseMove()
{
  if (!this->Dragging)
  {
    return;
  }
  const int* p = this->Interactor->GetEventPosition();
  const Eigen::Vector3d point = this->SpherePoint(p[0], p[1]);
  const Eigen::Quaterniond step = Eigen::Quaterniond::FromTwoVectors(this->LastPoint, point);
  this->LastPoint = point;
  this->Step = step;
  this->LastStepTime = this->Clock();
  this->Turn(step);
  this->Interactor->Render();
}

void vtkLumenTrackballStyle::OnLeftButtonUp()
{
  if (!this->Dragging)
  {
    return;
  }
  this->Dragging = false;
  const double angle = Eigen::AngleAxisd(this->Step).angle() * 180.0 / M_PI;
  if (this->Clock() - this->LastStepTime <= this->FlickTime && angle >= this->MinimumStepAngle)
  {
    this->Spinning = true;
    if (this->Interactor->GetInitialized())
    {
      this->TimerId = this->Interactor->CreateRepeatingTimer(this->TickMilliseconds);
    }
  }
}

bool vtkLumenTrackballStyle::Inertia()
{
  if (!this->Spinning)
  {
    return false;
  }
  Eigen::AngleAxisd step(this->Step);
  step.angle() *= this->Damping;
  this->Step = Eigen::Quaterniond(step);
  if (step.angle() * 180.0 / M_PI < this->MinimumStepAngle)
  {
    this->StopSpin();
    return false;
  }
  this->Turn(this->Step);
  return true;
}

void vtkLumenTrackballStyle::StopSpin()
{
  if (this->TimerId >= 0 && this->Interactor)
  {
    this->Interactor->DestroyTimer(this->TimerId);
  }
  this->TimerId = -1;
  this->Spinning = false;
}

void vtkLumenTrackballStyle::OnTimer()
{
  if (this->Inertia())
  {
    this->Interactor->Render();
  }
}

void vtkLumenTrackballStyle::OnMouseWheelForward()
{
  const int* p = this->Interactor->GetEventPosition();
  this->FindPokedRenderer(p[0], p[1]);
  this->Dolly(1.1);
}

void vtkLumenTrackballStyle::OnMouseWheelBackward()
{
  const int* p = this->Interactor->GetEventPosition();
  this->FindPokedRenderer(p[0], p[1]);
  this->Dolly(1.0 / 1.1);
}
