#include "vtkLumenSegmentation.h"

#include "vtkLumenStageSupport.h"

#include "lumenError.h"
#include "lumenSegmentation.h"

#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkStreamingDemandDrivenPipeline.h>

vtkStandardNewMacro(vtkLumenSegmentation);

struct vtkLumenSegmentation::Internals
{
  lumen::segmentation::SegmentationParameters Parameters;
  lumen::segmentation::SegmentationStatistics Statistics;
  std::shared_ptr<std::atomic<bool>> Cancel = std::make_shared<std::atomic<bool>>(false);
};

// A property kept in the parameter struct: Set<Name> marks the filter modified when it changes.
#define LUMEN_PARAMETER(Name, Type, Member)                                                        \
  void vtkLumenSegmentation::Set##Name(Type value)                                                 \
  {                                                                                                \
    if (this->Internal->Parameters.Member != value)                                                \
    {                                                                                              \
      this->Internal->Parameters.Member = value;                                                   \
      this->Modified();                                                                            \
    }                                                                                              \
  }                                                                                                \
  Type vtkLumenSegmentation::Get##Name()                                                           \
  {                                                                                                \
    return this->Internal->Parameters.Member;                                                      \
  }

LUMEN_PARAMETER(Propagation, double, Propagation)
LUMEN_PARAMETER(Curvature, double, Curvature)
LUMEN_PARAMETER(Advection, double, Advection)
LUMEN_PARAMETER(Iterations, int, Iterations)
LUMEN_PARAMETER(RmsThreshold, double, RmsThreshold)
LUMEN_PARAMETER(VolumeTolerance, double, VolumeTolerance)
LUMEN_PARAMETER(EdgeSigma, double, EdgeSigma)
LUMEN_PARAMETER(EdgeContrast, double, EdgeContrast)
LUMEN_PARAMETER(EdgeExponent, double, EdgeExponent)
LUMEN_PARAMETER(ThresholdLower, double, ThresholdLower)
LUMEN_PARAMETER(ThresholdUpper, double, ThresholdUpper)
LUMEN_PARAMETER(ThresholdSmoothness, double, ThresholdSmoothness)
LUMEN_PARAMETER(RoiMargin, double, RoiMargin)
LUMEN_PARAMETER(ResampleMm, double, ResampleMm)
LUMEN_PARAMETER(JoinGapMm, double, JoinGapMm)
#undef LUMEN_PARAMETER

vtkLumenSegmentation::vtkLumenSegmentation()
  : Internal(std::make_unique<Internals>())
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(2);
}

vtkLumenSegmentation::~vtkLumenSegmentation() = default;

void vtkLumenSegmentation::SetMode(const std::string& mode)
{
  if (this->Internal->Parameters.Mode != mode)
  {
    this->Internal->Parameters.Mode = mode;
    this->Modified();
  }
}

std::string vtkLumenSegmentation::GetMode()
{
  return this->Internal->Parameters.Mode;
}

void vtkLumenSegmentation::SetSpeedImage(const std::string& file)
{
  if (this->Internal->Parameters.SpeedImage != file)
  {
    this->Internal->Parameters.SpeedImage = file;
    this->Modified();
  }
}

std::string vtkLumenSegmentation::GetSpeedImage()
{
  return this->Internal->Parameters.SpeedImage;
}

bool vtkLumenSegmentation::ApplyPreset(const std::string& preset)
{
  try
  {
    this->Internal->Parameters.ApplyPreset(preset);
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return false;
  }
  this->Modified();
  return true;
}

void vtkLumenSegmentation::AddSeed(double x, double y, double z, double radius)
{
  lumen::segmentation::Seed seed;
  seed.Point = { x, y, z };
  seed.Radius = radius;
  this->Internal->Parameters.Seeds.push_back(seed);
  this->Modified();
}

void vtkLumenSegmentation::RemoveAllSeeds()
{
  if (!this->Internal->Parameters.Seeds.empty())
  {
    this->Internal->Parameters.Seeds.clear();
    this->Modified();
  }
}

int vtkLumenSegmentation::GetNumberOfSeeds()
{
  return static_cast<int>(this->Internal->Parameters.Seeds.size());
}

bool vtkLumenSegmentation::SetSeedsJSON(const char* json)
{
  try
  {
    this->Internal->Parameters.Seeds = lumen::segmentation::SegmentationParameters::SeedsFromJson(
      lumen::vtkwrap::StageJson(json, "seeds", "seeds"), "seeds");
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return false;
  }
  this->Modified();
  return true;
}

bool vtkLumenSegmentation::SetParametersJSON(const char* json)
{
  if (!lumen::vtkwrap::ReadStageJson(this, json, "segmentation", this->Internal->Parameters))
  {
    return false;
  }
  this->Modified();
  return true;
}

std::string vtkLumenSegmentation::GetParametersJSON()
{
  return lumen::vtkwrap::JsonText(this->Internal->Parameters.ToJson());
}

std::string vtkLumenSegmentation::GetStatisticsJSON()
{
  return lumen::vtkwrap::JsonText(this->Internal->Statistics.ToJson());
}

vtkImageData* vtkLumenSegmentation::GetLevelSetOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(1));
}

void vtkLumenSegmentation::SetAbortExecute(vtkTypeBool abort)
{
  this->Internal->Cancel->store(abort != 0);
  this->Superclass::SetAbortExecute(abort);
}

int vtkLumenSegmentation::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The outputs have the input's grid; the mask is unsigned char, the level set float.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  int extent[6];
  inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    if (inInfo->Has(vtkDataObject::SPACING()))
    {
      outInfo->Set(vtkDataObject::SPACING(), inInfo->Get(vtkDataObject::SPACING()), 3);
    }
    if (inInfo->Has(vtkDataObject::ORIGIN()))
    {
      outInfo->Set(vtkDataObject::ORIGIN(), inInfo->Get(vtkDataObject::ORIGIN()), 3);
    }
    vtkDataObject::SetPointDataActiveScalarInfo(
      outInfo, port == 0 ? VTK_UNSIGNED_CHAR : VTK_FLOAT, 1);
  }
  return 1;
}

int vtkLumenSegmentation::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // The level set needs the whole volume, whatever piece is asked for downstream.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  return 1;
}

int vtkLumenSegmentation::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* mask = vtkImageData::GetData(outputVector, 0);
  vtkImageData* levelSet = vtkImageData::GetData(outputVector, 1);
  mask->Initialize();
  levelSet->Initialize();
  this->Internal->Statistics = lumen::segmentation::SegmentationStatistics();
  if (!input || input->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  try
  {
    lumen::segmentation::RunOptions options;
    options.Threads = this->NumberOfThreads;
    const lumen::segmentation::SegmentationResult result =
      lumen::segmentation::Segment(input, this->Internal->Parameters,
        lumen::vtkwrap::AlgorithmProgress(this, this->Internal->Cancel), options);
    mask->ShallowCopy(result.Mask);
    levelSet->ShallowCopy(result.LevelSet);
    this->Internal->Statistics = result.Statistics;
  }
  catch (const lumen::CancelledError&)
  {
    mask->Initialize();
    levelSet->Initialize();
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "segmentation failed: " << e.what());
    return 0;
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenSegmentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Parameters: " << this->Internal->Parameters.ToJson().dump() << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Statistics: " << this->Internal->Statistics.ToJson().dump() << "\n";
}
