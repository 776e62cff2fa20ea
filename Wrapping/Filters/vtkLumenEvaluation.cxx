#include "vtkLumenEvaluation.h"

#include "vtkLumenStageSupport.h"

#include "lumenPath.h"
#include "lumenSegmentation.h"

#include <vtkImageData.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkLumenEvaluation);

std::string vtkLumenEvaluation::CompareMasks(vtkImageData* mask, vtkImageData* truth)
{
  if (!mask || !truth)
  {
    vtkErrorMacro(<< "CompareMasks: " << (mask ? "truth" : "mask") << " is None");
    return {};
  }
  try
  {
    return lumen::vtkwrap::JsonText(lumen::segmentation::CompareMasks(mask, truth).ToJson());
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "CompareMasks: " << e.what());
    return {};
  }
}

std::string vtkLumenEvaluation::EvaluatePath(
  vtkPolyData* path, vtkPolyData* reference, vtkPolyData* mesh)
{
  return this->EvaluatePath(path, reference, mesh, 4.0);
}

std::string vtkLumenEvaluation::EvaluatePath(
  vtkPolyData* path, vtkPolyData* reference, vtkPolyData* mesh, double tolerance)
{
  if (!path || !reference)
  {
    vtkErrorMacro(<< "EvaluatePath: " << (path ? "reference" : "path") << " is None");
    return {};
  }
  try
  {
    return lumen::vtkwrap::JsonText(
      lumen::path::EvaluatePath(path, reference, mesh, tolerance).ToJson());
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "EvaluatePath: " << e.what());
    return {};
  }
}

void vtkLumenEvaluation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
