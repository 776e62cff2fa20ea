#include "vtkLumenSurface.h"

#include "vtkLumenStageSupport.h"

#include "lumenError.h"
#include "lumenSurface.h"

#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkLumenSurface);

struct vtkLumenSurface::Internals
{
  lumen::surface::SurfaceParameters Parameters;
  lumen::surface::SurfaceQuality Quality;
  std::shared_ptr<std::atomic<bool>> Cancel = std::make_shared<std::atomic<bool>>(false);
};

namespace
{

template <class T>
bool Assign(T& member, const T& value)
{
  if (member == value)
  {
    return false;
  }
  member = value;
  return true;
}

} // namespace

vtkLumenSurface::vtkLumenSurface()
  : Internal(std::make_unique<Internals>())
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(2);
}

vtkLumenSurface::~vtkLumenSurface() = default;

void vtkLumenSurface::SetInputKind(const std::string& kind)
{
  if (Assign(this->Internal->Parameters.Input, kind))
  {
    this->Modified();
  }
}

std::string vtkLumenSurface::GetInputKind()
{
  return this->Internal->Parameters.Input;
}

void vtkLumenSurface::SetIsoValue(double value)
{
  if (Assign(this->Internal->Parameters.IsoValue, std::optional<double>(value)))
  {
    this->Modified();
  }
}

void vtkLumenSurface::UnsetIsoValue()
{
  if (Assign(this->Internal->Parameters.IsoValue, std::optional<double>()))
  {
    this->Modified();
  }
}

double vtkLumenSurface::GetIsoValue()
{
  const auto& p = this->Internal->Parameters;
  return p.IsoValue.value_or(p.Input == "levelset" ? 0.0 : 0.5);
}

void vtkLumenSurface::SetSmoothingIterations(int value)
{
  if (Assign(this->Internal->Parameters.SmoothingIterations, value))
  {
    this->Modified();
  }
}

int vtkLumenSurface::GetSmoothingIterations()
{
  return this->Internal->Parameters.SmoothingIterations;
}

void vtkLumenSurface::SetPassBand(double value)
{
  if (Assign(this->Internal->Parameters.PassBand, value))
  {
    this->Modified();
  }
}

double vtkLumenSurface::GetPassBand()
{
  return this->Internal->Parameters.PassBand;
}

void vtkLumenSurface::SetDecimatedTriangles(int value)
{
  if (Assign(this->Internal->Parameters.DecimatedTriangles, value))
  {
    this->Modified();
  }
}

int vtkLumenSurface::GetDecimatedTriangles()
{
  return this->Internal->Parameters.DecimatedTriangles;
}

void vtkLumenSurface::SetSeed(double x, double y, double z)
{
  using Point = std::optional<std::array<double, 3>>;
  if (Assign(this->Internal->Parameters.Seed, Point(std::array<double, 3>{ x, y, z })))
  {
    this->Modified();
  }
}

void vtkLumenSurface::UnsetSeed()
{
  if (Assign(this->Internal->Parameters.Seed, std::optional<std::array<double, 3>>()))
  {
    this->Modified();
  }
}

bool vtkLumenSurface::HasSeed()
{
  return this->Internal->Parameters.Seed.has_value();
}

bool vtkLumenSurface::SetParametersJSON(const char* json)
{
  if (!lumen::vtkwrap::ReadStageJson(this, json, "surface", this->Internal->Parameters))
  {
    return false;
  }
  this->Modified();
  return true;
}

std::string vtkLumenSurface::GetParametersJSON()
{
  return lumen::vtkwrap::JsonText(this->Internal->Parameters.ToJson());
}

std::string vtkLumenSurface::GetQualityJSON()
{
  return lumen::vtkwrap::JsonText(this->Internal->Quality.ToJson());
}

vtkPolyData* vtkLumenSurface::GetDecimatedOutput()
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(1));
}

void vtkLumenSurface::SetAbortExecute(vtkTypeBool abort)
{
  this->Internal->Cancel->store(abort != 0);
  this->Superclass::SetAbortExecute(abort);
}

int vtkLumenSurface::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkLumenSurface::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkPolyData* mesh = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* decimated = vtkPolyData::GetData(outputVector, 1);
  mesh->Initialize();
  decimated->Initialize();
  this->Internal->Quality = lumen::surface::SurfaceQuality();
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  try
  {
    const lumen::surface::SurfaceResult result = lumen::surface::ExtractSurface(input,
      this->Internal->Parameters, lumen::vtkwrap::AlgorithmProgress(this, this->Internal->Cancel));
    mesh->ShallowCopy(result.Mesh);
    if (result.Decimated)
    {
      decimated->ShallowCopy(result.Decimated);
    }
    this->Internal->Quality = result.Quality;
    for (const std::string& warning : result.Warnings)
    {
      vtkWarningMacro(<< warning);
    }
  }
  catch (const lumen::CancelledError&)
  {
    mesh->Initialize();
    decimated->Initialize();
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenSurface::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Parameters: " << this->Internal->Parameters.ToJson().dump() << "\n";
  os << indent << "Quality: " << this->Internal->Quality.ToJson().dump() << "\n";
}
