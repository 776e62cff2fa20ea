#include "vtkLumenCoverage.h"

#include "lumenCoverageStudy.h"
#include "lumenError.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkLumenCoverage);

struct vtkLumenCoverage::Internals
{
  lumen::Json Study;
  std::shared_ptr<std::atomic<bool>> Cancel = std::make_shared<std::atomic<bool>>(false);
};

vtkLumenCoverage::vtkLumenCoverage()
  : Internal(std::make_unique<Internals>())
{
  this->SetNumberOfInputPorts(2);
}

vtkLumenCoverage::~vtkLumenCoverage() = default;

std::string vtkLumenCoverage::GetStudyJSON()
{
  return this->Internal->Study.dump(2);
}

void vtkLumenCoverage::SetAbortExecute(vtkTypeBool abort)
{
  this->Internal->Cancel->store(abort != 0);
  this->Superclass::SetAbortExecute(abort);
}

int vtkLumenCoverage::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkLumenCoverage::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* surface = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* path = vtkPolyData::GetData(inputVector[1]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  output->Initialize();
  this->Internal->Study = lumen::Json();
  if (!surface || surface->GetNumberOfCells() == 0)
  {
    return 1;
  }
  lumen::rendering::CoverageParameters coverage;
  coverage.FieldOfView = this->FieldOfView;
  coverage.ViewingDistance = this->ViewingDistance;
  lumen::rendering::VisitParameters visits;
  visits.MinimumPatchArea = this->MinimumPatchArea;
  visits.MaximumPoses = this->MaximumPoses;
  const lumen::Progress progress(
    [this](double f, const std::string&) { this->UpdateProgress(f); }, this->Internal->Cancel);
  try
  {
    const lumen::rendering::CoverageStudy study =
      lumen::rendering::RunCoverageStudy(surface, path, coverage, visits, progress);
    output->ShallowCopy(study.SeenSurface);
    this->Internal->Study = study.ToJson();
  }
  catch (const lumen::CancelledError&)
  {
    output->Initialize();
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "coverage: " << e.what());
    return 0;
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenCoverage::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FieldOfView: " << this->FieldOfView << "\n";
  os << indent << "ViewingDistance: " << this->ViewingDistance << "\n";
  os << indent << "MinimumPatchArea: " << this->MinimumPatchArea << "\n";
  os << indent << "MaximumPoses: " << this->MaximumPoses << "\n";
  os << indent << "Study: " << this->Internal->Study.dump() << "\n";
}
