#include "vtkLumenRun.h"

#include "vtkLumenStageSupport.h"

#include "lumenError.h"
#include "lumenPipeline.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <map>
#include <optional>

vtkStandardNewMacro(vtkLumenRun);

using lumen::pipeline::Stage;

struct vtkLumenRun::Internals
{
  lumen::pipeline::RunParameters Parameters; ///< as set
  lumen::pipeline::RunParameters Effective;  ///< after the last update
  lumen::Json Evaluation;
  vtkSmartPointer<vtkImageData> TextureImage;
  bool Ran = false; ///< Effective and Evaluation are those of Parameters
  /// A user's volume, read by RequestInformation (its grid is the images' extent) for
  /// RequestData, with the parameters LoadSource completed; kept until the next update.
  std::optional<lumen::pipeline::RunResult> Source;
  lumen::pipeline::RunParameters SourceParameters;
  bool SourceCancelled = false; ///< the read was aborted: the update ends there
  std::shared_ptr<std::atomic<bool>> Cancel = std::make_shared<std::atomic<bool>>(false);
};

namespace
{

/// Each stage's share of the run's progress, from where a small phantom's run spends its time.
const std::map<Stage, std::pair<double, double>>& StageShares()
{
  static const std::map<Stage, std::pair<double, double>> shares{ { Stage::Source, { 0.0, 0.05 } },
    { Stage::Segmentation, { 0.05, 0.5 } }, { Stage::Surface, { 0.5, 0.65 } },
    { Stage::Texture, { 0.65, 0.8 } }, { Stage::Path, { 0.8, 0.95 } },
    { Stage::Evaluation, { 0.95, 1.0 } } };
  return shares;
}

} // namespace

vtkLumenRun::vtkLumenRun()
  : Internal(std::make_unique<Internals>())
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(6);
}

vtkLumenRun::~vtkLumenRun() = default;

bool vtkLumenRun::SetParametersJSON(const char* json)
{
  try
  {
    lumen::pipeline::RunParameters parameters = lumen::pipeline::RunParameters::FromJson(
      lumen::vtkwrap::StageJson(json, "", "run parameters"), "run parameters");
    parameters.Validate();
    this->Internal->Parameters = parameters;
    this->Internal->Ran = false;
  }
  catch (const lumen::Error& e)
  {
    vtkErrorMacro(<< e.what());
    return false;
  }
  this->Modified();
  return true;
}

std::string vtkLumenRun::GetParametersJSON()
{
  return lumen::vtkwrap::JsonText(
    (this->Internal->Ran ? this->Internal->Effective : this->Internal->Parameters).ToJson());
}

std::string vtkLumenRun::GetEvaluationJSON()
{
  return lumen::vtkwrap::JsonText(this->Internal->Evaluation);
}

vtkImageData* vtkLumenRun::GetTextureImage()
{
  return this->Internal->TextureImage;
}

vtkPolyData* vtkLumenRun::GetPolyDataOutput(int port)
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(port));
}

void vtkLumenRun::SetAbortExecute(vtkTypeBool abort)
{
  this->Internal->Cancel->store(abort != 0);
  this->Superclass::SetAbortExecute(abort);
}

int vtkLumenRun::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port <= MASK ? "vtkImageData" : "vtkPolyData");
  return 1;
}

int vtkLumenRun::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // The phantom's grid is known before it is generated; a user's volume is read here, as VTK's
  // readers read a header, so that image filters downstream see its extent.
  this->Internal->Source.reset();
  this->Internal->SourceCancelled = false;
  lumen::ImageGeometry grid;
  try
  {
    if (this->Internal->Parameters.IsPhantom())
    {
      grid = lumen::phantom::GetGrid(this->Internal->Parameters.Phantom);
    }
    else
    {
      this->Internal->SourceParameters = this->Internal->Parameters;
      this->SetProgressText(lumen::pipeline::StageName(Stage::Source));
      const auto& share = StageShares().at(Stage::Source);
      this->Internal->Source = lumen::pipeline::LoadSource(this->Internal->SourceParameters,
        lumen::vtkwrap::AlgorithmProgress(this, this->Internal->Cancel, share.first, share.second));
      this->SetProgressText(nullptr);
      grid = lumen::io::GetGeometry(this->Internal->Source->Volume);
    }
  }
  catch (const lumen::CancelledError&)
  {
    this->SetProgressText(nullptr);
    this->Internal->SourceCancelled = true;
    return 1;
  }
  catch (const std::exception& e)
  {
    this->SetProgressText(nullptr);
    vtkErrorMacro(<< e.what());
    return 0;
  }
  const int extent[6] = { 0, grid.Size[0] - 1, 0, grid.Size[1] - 1, 0, grid.Size[2] - 1 };
  for (int port = VOLUME; port <= MASK; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    outInfo->Set(vtkDataObject::SPACING(), grid.Spacing.data(), 3);
    outInfo->Set(vtkDataObject::ORIGIN(), grid.Origin.data(), 3);
  }
  return 1;
}

int vtkLumenRun::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  for (int port = 0; port < this->GetNumberOfOutputPorts(); ++port)
  {
    vtkDataObject::GetData(outputVector, port)->Initialize();
  }
  this->Internal->Evaluation = lumen::Json();
  this->Internal->TextureImage = nullptr;
  this->Internal->Ran = false;
  if (this->Internal->SourceCancelled)
  {
    this->Internal->SourceCancelled = false;
    return 1;
  }
  lumen::pipeline::RunParameters parameters = this->Internal->Parameters;
  lumen::pipeline::RunCallbacks callbacks;
  callbacks.Begin = [this](Stage stage)
  {
    this->SetProgressText(lumen::pipeline::StageName(stage));
    const auto& share = StageShares().at(stage);
    return lumen::vtkwrap::AlgorithmProgress(
      this, this->Internal->Cancel, share.first, share.second);
  };
  lumen::pipeline::RunResult result;
  try
  {
    if (this->Internal->Source)
    {
      result = std::move(*this->Internal->Source);
      parameters = this->Internal->SourceParameters;
      this->Internal->Source.reset();
      lumen::pipeline::RunStages(parameters, result, callbacks);
    }
    else
    {
      result = lumen::pipeline::ExecuteRun(parameters, callbacks);
    }
  }
  catch (const lumen::CancelledError&)
  {
    this->SetProgressText(nullptr);
    return 1;
  }
  catch (const std::exception& e)
  {
    this->SetProgressText(nullptr);
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->SetProgressText(nullptr);
  vtkImageData::GetData(outputVector, VOLUME)->ShallowCopy(result.Volume);
  vtkImageData::GetData(outputVector, MASK)->ShallowCopy(result.Segmentation.Mask);
  vtkPolyData::GetData(outputVector, SURFACE)->ShallowCopy(result.Surface.Mesh);
  if (result.Texture)
  {
    vtkPolyData::GetData(outputVector, TEXTURED_SURFACE)->ShallowCopy(result.Texture->Mesh);
  }
  vtkPolyData::GetData(outputVector, CENTROIDS)->ShallowCopy(result.Path.Centroids);
  vtkPolyData::GetData(outputVector, PATH)->ShallowCopy(result.Path.Path);
  this->Internal->Effective = parameters;
  this->Internal->Evaluation = result.Evaluation;
  this->Internal->TextureImage = result.TextureImage;
  this->Internal->Ran = true;
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenRun::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Parameters: " << this->Internal->Parameters.ToJson().dump() << "\n";
  os << indent << "Evaluation: " << this->Internal->Evaluation.dump() << "\n";
}
