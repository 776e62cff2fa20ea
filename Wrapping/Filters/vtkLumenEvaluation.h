// vtkLumenEvaluation: the measures `lumen evaluate` and a phantom run report, for scripts that
// compare their own results with a ground truth: mask agreement (Dice, Jaccard, volumes, surface
// distances; lumen::segmentation::CompareMasks) and a path against a reference centreline (mean,
// 95th percentile and largest distance, coverage, inside fraction and clearance with the mesh;
// lumen::path::EvaluatePath). Each returns the JSON of evaluation.json's section; on bad input
// (grids that differ, an empty path) a vtkErrorMacro names the problem and
// the result is an empty string.
#ifndef vtkLumenEvaluation_h
#define vtkLumenEvaluation_h

#include "vtkLumenFiltersModule.h"

#include <vtkObject.h>

#include <string>

class vtkImageData;
class vtkPolyData;

class VTKLUMENFILTERS_EXPORT vtkLumenEvaluation : public vtkObject
{
public:
  static vtkLumenEvaluation* New();
  vtkTypeMacro(vtkLumenEvaluation, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Agreement of two masks on the same grid (non-zero = inside): evaluation.json's
  /// "segmentation".
  std::string CompareMasks(vtkImageData* mask, vtkImageData* truth);

  /// A path against a reference centreline (the nearest of its polylines), with the lumen
  /// surface when given (inside fraction, clearance): evaluation.json's "path". Tolerance: the
  /// distance (mm) within which the reference counts as covered (default 4).
  std::string EvaluatePath(vtkPolyData* path, vtkPolyData* reference, vtkPolyData* mesh);
  std::string EvaluatePath(
    vtkPolyData* path, vtkPolyData* reference, vtkPolyData* mesh, double tolerance);

protected:
  vtkLumenEvaluation() = default;
  ~vtkLumenEvaluation() override = default;

private:
  vtkLumenEvaluation(const vtkLumenEvaluation&) = delete;
  void operator=(const vtkLumenEvaluation&) = delete;
};

#endif
