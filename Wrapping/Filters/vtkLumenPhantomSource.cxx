#include "vtkLumenPhantomSource.h"

#include "vtkLumenStageSupport.h"

#include "lumenError.h"
#include "lumenPhantom.h"

#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

vtkStandardNewMacro(vtkLumenPhantomSource);

struct vtkLumenPhantomSource::Internals
{
  lumen::phantom::PhantomParameters Parameters;
  lumen::Json Seeds;
  std::shared_ptr<std::atomic<bool>> Cancel = std::make_shared<std::atomic<bool>>(false);
};

#define LUMEN_PARAMETER(Name, Type, Member)                                                        \
  void vtkLumenPhantomSource::Set##Name(Type value)                                                \
  {                                                                                                \
    if (this->Internal->Parameters.Member != value)                                                \
    {                                                                                              \
      this->Internal->Parameters.Member = value;                                                   \
      this->Modified();                                                                            \
    }                                                                                              \
  }

LUMEN_PARAMETER(Organ, const std::string&, Organ)
LUMEN_PARAMETER(Collapsed, bool, Collapsed)
LUMEN_PARAMETER(Size, const std::string&, Size)
LUMEN_PARAMETER(Modality, const std::string&, Modality)
LUMEN_PARAMETER(Seed, unsigned int, Seed)
LUMEN_PARAMETER(NoiseHU, double, NoiseHU)
LUMEN_PARAMETER(FluidLevel, bool, FluidLevel)
#undef LUMEN_PARAMETER

std::string vtkLumenPhantomSource::GetOrgan()
{
  return this->Internal->Parameters.Organ;
}

bool vtkLumenPhantomSource::GetCollapsed()
{
  return this->Internal->Parameters.Collapsed;
}

std::string vtkLumenPhantomSource::GetSize()
{
  return this->Internal->Parameters.Size;
}

std::string vtkLumenPhantomSource::GetModality()
{
  return this->Internal->Parameters.Modality;
}

unsigned int vtkLumenPhantomSource::GetSeed()
{
  return this->Internal->Parameters.Seed;
}

double vtkLumenPhantomSource::GetNoiseHU()
{
  return this->Internal->Parameters.NoiseHU;
}

bool vtkLumenPhantomSource::GetFluidLevel()
{
  return this->Internal->Parameters.FluidLevel;
}

vtkLumenPhantomSource::vtkLumenPhantomSource()
  : Internal(std::make_unique<Internals>())
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(3);
}

vtkLumenPhantomSource::~vtkLumenPhantomSource() = default;

bool vtkLumenPhantomSource::SetParametersJSON(const char* json)
{
  if (!lumen::vtkwrap::ReadStageJson(this, json, "phantom", this->Internal->Parameters))
  {
    return false;
  }
  this->Modified();
  return true;
}

std::string vtkLumenPhantomSource::GetParametersJSON()
{
  return lumen::vtkwrap::JsonText(this->Internal->Parameters.ToJson());
}

std::string vtkLumenPhantomSource::GetSeedsJSON()
{
  return lumen::vtkwrap::JsonText(this->Internal->Seeds);
}

vtkImageData* vtkLumenPhantomSource::GetTruthMaskOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(1));
}

vtkPolyData* vtkLumenPhantomSource::GetCenterlineOutput()
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(2));
}

void vtkLumenPhantomSource::SetAbortExecute(vtkTypeBool abort)
{
  this->Internal->Cancel->store(abort != 0);
  this->Superclass::SetAbortExecute(abort);
}

int vtkLumenPhantomSource::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 2 ? "vtkPolyData" : "vtkImageData");
  return 1;
}

int vtkLumenPhantomSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  lumen::ImageGeometry grid;
  try
  {
    this->Internal->Parameters.Validate();
    grid = lumen::phantom::GetGrid(this->Internal->Parameters);
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  const int extent[6] = { 0, grid.Size[0] - 1, 0, grid.Size[1] - 1, 0, grid.Size[2] - 1 };
  const bool rgb = this->Internal->Parameters.Modality == "rgb";
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    outInfo->Set(vtkDataObject::SPACING(), grid.Spacing.data(), 3);
    outInfo->Set(vtkDataObject::ORIGIN(), grid.Origin.data(), 3);
    if (port == 0)
    {
      vtkDataObject::SetPointDataActiveScalarInfo(
        outInfo, rgb ? VTK_UNSIGNED_CHAR : VTK_SHORT, rgb ? 3 : 1);
    }
    else
    {
      vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_UNSIGNED_CHAR, 1);
    }
  }
  return 1;
}

int vtkLumenPhantomSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* volume = vtkImageData::GetData(outputVector, 0);
  vtkImageData* mask = vtkImageData::GetData(outputVector, 1);
  vtkPolyData* centerline = vtkPolyData::GetData(outputVector, 2);
  this->Internal->Seeds = lumen::Json();
  try
  {
    const lumen::phantom::Phantom phantom = lumen::phantom::Generate(
      this->Internal->Parameters, lumen::vtkwrap::AlgorithmProgress(this, this->Internal->Cancel));
    volume->ShallowCopy(phantom.Volume);
    mask->ShallowCopy(phantom.Mask);
    centerline->ShallowCopy(phantom.Centerline);
    this->Internal->Seeds = phantom.Seeds;
  }
  catch (const lumen::CancelledError&)
  {
    volume->Initialize();
    mask->Initialize();
    centerline->Initialize();
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenPhantomSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Parameters: " << this->Internal->Parameters.ToJson().dump() << "\n";
  os << indent << "Seeds: " << this->Internal->Seeds.dump() << "\n";
}
