// vtkLumenBSplinePath: the walk-through path (report, section "automated path", step 3). Fits a
// B-spline of degree p with h+1 control points to the slice centroids (input 0, in order) by
// least squares, passing exactly through the first and last centroid, with chord-length
// parameters (lumenBSpline.h). Output: one polyline resampled at a fixed arc-length step with
// point data "ArcLength" (mm), "Tangent", "Normal", "Binormal" (rotation-minimising frames, so a
// camera riding it does not spin) and, when known, "Radius" (the local lumen radius, mm).
//
// With the lumen surface on input 1 (optional) every sample is checked: it must be inside with
// a clearance of at least MinimumClearanceRatio times the local radius (the centroids' own
// distance to the wall, interpolated). Where the fit cuts a corner, the filter refines - a knot
// in that span (more control points there) while the span holds data, else the nearby
// centroids weigh more (the curve is pulled to them) - and refits, up to
// MaximumNumberOfRefinements times. A path that still leaves the lumen is an error unless
// AllowOutside is on (then a warning; "Inside" marks each sample); a path inside that misses
// the clearance is a warning, or an error when Strict is on. Point data "Clearance" (mm)
// and "Inside" are added; GetRefinementReport() says what was done.
//
// The fit and the refinement are lumen::path::FitWithClearance (lumenPathRefinement.h); progress
// is reported once per refinement round and every 256 samples checked, and an abort
// (SetAbortExecute) is checked as often.
//
// Error policy: no centroids gives an empty output. Fewer centroids than the degree needs, more
// control points than centroids, or a path outside the lumen: vtkErrorMacro, the request fails.
// An abort: an empty output, success.
#ifndef vtkLumenBSplinePath_h
#define vtkLumenBSplinePath_h

#include "lumenPathRanges.h"

#include <vtkPolyDataAlgorithm.h>

#include <memory>
#include <string>

namespace lumen
{
namespace path
{
class LumenClearance;
}
}

class vtkLumenBSplinePath : public vtkPolyDataAlgorithm
{
public:
  static vtkLumenBSplinePath* New();
  vtkTypeMacro(vtkLumenBSplinePath, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The lumen surface for the clearance check (input 1, optional).
  void SetSurfaceData(vtkPolyData* surface) { this->SetInputData(1, surface); }
  void SetSurfaceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  ///@{
  /// Degree p of the B-spline. Default 3 (cubic), range [1, 7].
  vtkSetClampMacro(Degree, int, lumen::path::MinimumDegree, lumen::path::MaximumDegree);
  vtkGetMacro(Degree, int);
  ///@}

  ///@{
  /// Number of control points h+1 (0, the default: one per three centroids, at least p+1).
  /// Range [0, 100000]; more than the number of centroids is an error.
  vtkSetClampMacro(NumberOfControlPoints, int, 0, lumen::path::MaximumControlPoints);
  vtkGetMacro(NumberOfControlPoints, int);
  ///@}

  ///@{
  /// Arc-length step of the output samples in mm. Default 1.0, range [0.001, 1000].
  vtkSetClampMacro(Step, double, lumen::path::MinimumStep, lumen::path::MaximumStep);
  vtkGetMacro(Step, double);
  ///@}

  ///@{
  /// Required clearance as a fraction of the local lumen radius. Default 0.3, range [0, 1].
  vtkSetClampMacro(MinimumClearanceRatio, double, lumen::path::MinimumClearanceRatio,
    lumen::path::MaximumClearanceRatio);
  vtkGetMacro(MinimumClearanceRatio, double);
  ///@}

  ///@{
  /// Refinement rounds before giving up. Default 20, range [0, 1000].
  vtkSetClampMacro(MaximumNumberOfRefinements, int, 0, lumen::path::MaximumRefinements);
  vtkGetMacro(MaximumNumberOfRefinements, int);
  ///@}

  ///@{
  /// Output a path that still leaves the lumen, with a warning (default off: an error). For
  /// comparisons (the report's axis planes), never for a fly-through.
  vtkSetMacro(AllowOutside, bool);
  vtkGetMacro(AllowOutside, bool);
  vtkBooleanMacro(AllowOutside, bool);
  ///@}

  ///@{
  /// A path with every sample inside but some closer to the wall than MinimumClearanceRatio is
  /// an error when Strict is on; off (the default) it is written with a warning naming the arc
  /// length and the clearance reached.
  vtkSetMacro(Strict, bool);
  vtkGetMacro(Strict, bool);
  vtkBooleanMacro(Strict, bool);
  ///@}

  /// After an update: refinement rounds done, control points used, the smallest ratio of
  /// clearance to local radius (negative when a sample is outside), samples outside.
  int GetNumberOfRefinements() const { return this->Refinements; }
  int GetNumberOfControlPointsUsed() const { return this->ControlPointsUsed; }
  double GetMinimumRatio() const { return this->MinimumRatio; }
  int GetNumberOfSamplesOutside() const { return this->SamplesOutside; }
  const std::string& GetRefinementReport() const { return this->RefinementReport; }

#ifndef __VTK_WRAP__
  /// The clearance of the surface (input 1) built once by the caller, so that the paths of
  /// many branches on one surface share it (else each update builds its own). It must be the
  /// clearance of input 1; without input 1 it is not used.
  void SetClearance(std::shared_ptr<const lumen::path::LumenClearance> clearance);
#endif

protected:
  vtkLumenBSplinePath();
  ~vtkLumenBSplinePath() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  int Degree = 3;
  int NumberOfControlPoints = 0;
  double Step = 1.0;
  double MinimumClearanceRatio = 0.3;
  int MaximumNumberOfRefinements = 20;
  bool AllowOutside = false;
  bool Strict = false;

  int Refinements = 0;
  int ControlPointsUsed = 0;
  double MinimumRatio = 0.0;
  int SamplesOutside = 0;
  std::string RefinementReport;
  std::shared_ptr<const lumen::path::LumenClearance> Clearance;

private:
  vtkLumenBSplinePath(const vtkLumenBSplinePath&) = delete;
  void operator=(const vtkLumenBSplinePath&) = delete;
};

#endif
