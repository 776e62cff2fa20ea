// vtkLumenCoverage: how much of the lumen wall the walk-through shows (lumen::rendering::
// RunCoverageStudy, as `lumen coverage` and `lumen run` measure it with the ray-cast method, no
// display needed): flying the path one way, back, both ways, and after visiting the unseen
// patches. Input 0: the closed lumen surface; input 1: the path (vtkLumenBSplinePath's output,
// with its Tangent frames). Output: the surface with cell data "Seen" (0/1, after the visits),
// which a mapper can colour by. GetStudyJSON gives
// coverage.json. Documentation/coverage.md says what counts as seen.
//
// Error policy: an empty surface gives an empty output; bad parameters, a path without tangents
// or a path sample outside the surface: vtkErrorMacro naming it, the request fails. Progress as
// the study reports it; SetAbortExecute(1) leaves an empty output.
#ifndef vtkLumenCoverage_h
#define vtkLumenCoverage_h

#include "vtkLumenRenderingModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <atomic>
#include <memory>
#include <string>

class VTKLUMENRENDERING_EXPORT vtkLumenCoverage : public vtkPolyDataAlgorithm
{
public:
  static vtkLumenCoverage* New();
  vtkTypeMacro(vtkLumenCoverage, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The path (input 1).
  void SetPathConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetPathData(vtkPolyData* path) { this->SetInputData(1, path); }

  ///@{
  /// Full angle of the endoscope's circular field of view, degrees. Default 110, range [30, 170].
  vtkSetClampMacro(FieldOfView, double, 30.0, 170.0);
  vtkGetMacro(FieldOfView, double);
  ///@}

  ///@{
  /// Distance beyond which the wall counts as not seen, mm. Default 60, range [0.001, 1e6].
  vtkSetClampMacro(ViewingDistance, double, 0.001, 1e6);
  vtkGetMacro(ViewingDistance, double);
  ///@}

  ///@{
  /// Unseen patches smaller than this are not visited (mm^2). Default 1, range [0, 1e9].
  vtkSetClampMacro(MinimumPatchArea, double, 0.0, 1e9);
  vtkGetMacro(MinimumPatchArea, double);
  ///@}

  ///@{
  /// At most this many poses are added to visit the unseen patches. Default 500, [0, 100000].
  vtkSetClampMacro(MaximumPoses, int, 0, 100000);
  vtkGetMacro(MaximumPoses, int);
  ///@}

  /// After an update: coverage.json (path samples, triangles, area, and the seen fractions one
  /// way, back, both ways and after the visits).
  std::string GetStudyJSON();

  /// Also cancels a running study (its lumen::Progress), from any thread.
  void SetAbortExecute(vtkTypeBool abort) override;

protected:
  vtkLumenCoverage();
  ~vtkLumenCoverage() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double FieldOfView = 110.0;
  double ViewingDistance = 60.0;
  double MinimumPatchArea = 1.0;
  int MaximumPoses = 500;

private:
  vtkLumenCoverage(const vtkLumenCoverage&) = delete;
  void operator=(const vtkLumenCoverage&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
