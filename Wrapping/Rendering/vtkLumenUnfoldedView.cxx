#include "vtkLumenUnfoldedView.h"

#include "lumenCoverageStudy.h"
#include "lumenUnfoldedView.h"

#include <vtkAlgorithmOutput.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

vtkStandardNewMacro(vtkLumenUnfoldedView);

vtkLumenUnfoldedView::vtkLumenUnfoldedView()
{
  this->SetNumberOfInputPorts(3);
}

void vtkLumenUnfoldedView::SetPathData(vtkPolyData* path)
{
  this->SetInputData(1, path);
}

void vtkLumenUnfoldedView::SetTextureData(vtkImageData* texture)
{
  this->SetInputData(2, texture);
}

int vtkLumenUnfoldedView::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 2 ? "vtkImageData" : "vtkPolyData");
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkLumenUnfoldedView::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The rows are the path's samples: bring the path up to date to know them.
  if (vtkAlgorithmOutput* connection = this->GetInputConnection(1, 0))
  {
    connection->GetProducer()->Update(connection->GetIndex());
  }
  vtkPolyData* path = vtkPolyData::GetData(inputVector[1]);
  const int rows = path ? static_cast<int>(path->GetNumberOfPoints()) : 0;
  int extent[6] = { 0, this->AngleSamples - 1, 0, rows - 1, 0, 0 };
  if (rows == 0)
  {
    extent[0] = extent[2] = extent[4] = 0;
    extent[1] = extent[3] = extent[5] = -1;
  }
  vtkInformation* out = outputVector->GetInformationObject(0);
  out->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  out->Set(vtkDataObject::SPACING(), 1.0, 1.0, 1.0);
  out->Set(vtkDataObject::ORIGIN(), 0.0, 0.0, 0.0);
  vtkDataObject::SetPointDataActiveScalarInfo(out, VTK_UNSIGNED_CHAR, 3);
  return 1;
}

int vtkLumenUnfoldedView::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  if (vtkInformation* texture = inputVector[2]->GetInformationObject(0))
  {
    if (texture->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      texture->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
        texture->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
  return 1;
}

int vtkLumenUnfoldedView::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* surface = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* path = vtkPolyData::GetData(inputVector[1]);
  vtkImageData* texture = vtkImageData::GetData(inputVector[2]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  output->Initialize();
  if (this->GetAbortExecute() || !surface || surface->GetNumberOfCells() == 0 || !path ||
    path->GetNumberOfPoints() == 0)
  {
    return 1;
  }
  lumen::rendering::UnfoldedViewParameters parameters;
  parameters.AngleSamples = this->AngleSamples;
  parameters.MaximumDistance = this->MaximumDistance;
  lumen::rendering::UnfoldedViewColouring colouring;
  colouring.Texture = texture;
  try
  {
    lumen::rendering::CheckPathInside(surface, path);
    const lumen::rendering::UnfoldedView view =
      lumen::rendering::ComputeUnfoldedView(surface, path, parameters, colouring);
    output->ShallowCopy(view.Image);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "unfolded view: " << e.what());
    return 0;
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenUnfoldedView::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "AngleSamples: " << this->AngleSamples << "\n";
  os << indent << "MaximumDistance: " << this->MaximumDistance << "\n";
}
