#include "vtkLumenWalkThroughCamera.h"

#include "lumenError.h"
#include "lumenWalkThrough.h"

#include <vtkCamera.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <optional>

vtkStandardNewMacro(vtkLumenWalkThroughCamera);

struct vtkLumenWalkThroughCamera::Internals
{
  std::optional<lumen::rendering::WalkThrough> Walk;
};

vtkLumenWalkThroughCamera::vtkLumenWalkThroughCamera()
  : Internal(std::make_unique<Internals>())
{
}

vtkLumenWalkThroughCamera::~vtkLumenWalkThroughCamera() = default;

bool vtkLumenWalkThroughCamera::SetPath(vtkPolyData* path)
{
  if (!path)
  {
    vtkErrorMacro(<< "SetPath: the path is None");
    return false;
  }
  try
  {
    this->Internal->Walk.emplace(path);
  }
  catch (const lumen::Error& e)
  {
    this->Internal->Walk.reset();
    vtkErrorMacro(<< "SetPath: " << e.what());
    return false;
  }
  this->SetArcLength(this->ArcLength);
  this->Modified();
  return true;
}

double vtkLumenWalkThroughCamera::GetLength()
{
  return this->Internal->Walk ? this->Internal->Walk->GetLength() : 0.0;
}

void vtkLumenWalkThroughCamera::SetArcLength(double s)
{
  const double clamped = std::clamp(s, 0.0, this->GetLength());
  if (this->Internal->Walk)
  {
    this->Internal->Walk->SetArcLength(clamped);
  }
  if (clamped != this->ArcLength)
  {
    this->ArcLength = clamped;
    this->Modified();
  }
}

double vtkLumenWalkThroughCamera::GetArcLength()
{
  return this->ArcLength;
}

void vtkLumenWalkThroughCamera::SetFraction(double fraction)
{
  this->SetArcLength(std::clamp(fraction, 0.0, 1.0) * this->GetLength());
}

bool vtkLumenWalkThroughCamera::LoadKeyframes(const std::string& file)
{
  if (!this->Internal->Walk)
  {
    vtkErrorMacro(<< "LoadKeyframes: set the path first");
    return false;
  }
  try
  {
    this->Internal->Walk->LoadKeyframes(file);
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< "LoadKeyframes: " << e.what());
    return false;
  }
  this->Modified();
  return true;
}

void vtkLumenWalkThroughCamera::Apply(vtkCamera* camera)
{
  if (!camera || !this->Internal->Walk)
  {
    vtkErrorMacro(<< "Apply: " << (camera ? "no path set" : "the camera is None"));
    return;
  }
  this->Internal->Walk->ApplyTo(camera, this->FocalDistance);
}

void vtkLumenWalkThroughCamera::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Length: " << this->GetLength() << "\n";
  os << indent << "ArcLength: " << this->ArcLength << "\n";
  os << indent << "FocalDistance: " << this->FocalDistance << "\n";
}
