// vtkLumenSliceCentroids: cuts a closed lumen surface with a family of planes and outputs one
// centroid per plane (report, section "automated path", steps 1-2), with point data "Normal"
// (the plane normal), "Area" (mm^2), "Perimeter" (mm) and "EquivalentRadius" (sqrt(area/pi),
// mm), joined in order by one polyline. See lumenCentroids.h for the two plane families.
//
// Error policy: an empty input gives an empty output. A start or end point outside the lumen,
// or a mesh without triangles, is an error (vtkErrorMacro, the request fails). Degenerate
// triangles, several components, non-manifold edges on a plane, planes that miss the mesh and a
// march that stops short of the end point are warnings. Progress is reported at least once per
// plane; an abort (SetAbortExecute) is checked as often, and gives an empty output and success.
#ifndef vtkLumenSliceCentroids_h
#define vtkLumenSliceCentroids_h

#include "lumenProgress.h"

#include "lumenPathRanges.h"

#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

class vtkLumenSliceCentroids : public vtkPolyDataAlgorithm
{
public:
  static vtkLumenSliceCentroids* New();
  vtkTypeMacro(vtkLumenSliceCentroids, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum PlaneMode
  {
    ADAPTIVE = 0,
    AXIS = 1
  };

  ///@{
  /// Plane family: ADAPTIVE (default) or AXIS (the report's parallel planes).
  vtkSetClampMacro(Mode, int, ADAPTIVE, AXIS);
  vtkGetMacro(Mode, int);
  void SetModeToAdaptive() { this->SetMode(ADAPTIVE); }
  void SetModeToAxis() { this->SetMode(AXIS); }
  ///@}

  ///@{
  /// Distance between consecutive planes in mm. Default 2.0, range [0.01, 1000].
  vtkSetClampMacro(
    PlaneSpacing, double, lumen::path::MinimumPlaneSpacing, lumen::path::MaximumPlaneSpacing);
  vtkGetMacro(PlaneSpacing, double);
  ///@}

  ///@{
  /// AXIS mode only: the number of planes (0, the default: from PlaneSpacing). Range [0, 100000].
  vtkSetClampMacro(NumberOfPlanes, int, 0, 100000);
  vtkGetMacro(NumberOfPlanes, int);
  ///@}

  ///@{
  /// ADAPTIVE mode: the march stops after this many planes. Default 10000, range [1, 1000000].
  vtkSetClampMacro(MaximumNumberOfPlanes, int, 1, 1000000);
  vtkGetMacro(MaximumNumberOfPlanes, int);
  ///@}

  ///@{
  /// The path's first point (mm, inside the lumen), used when UseStartPoint is on (default
  /// off: the ends are the two surface points farthest apart along the surface).
  vtkSetVector3Macro(StartPoint, double);
  vtkGetVector3Macro(StartPoint, double);
  vtkSetMacro(UseStartPoint, bool);
  vtkGetMacro(UseStartPoint, bool);
  vtkBooleanMacro(UseStartPoint, bool);
  ///@}

  ///@{
  /// The path's last point (mm, inside the lumen), used when UseEndPoint is on (default off).
  vtkSetVector3Macro(EndPoint, double);
  vtkGetVector3Macro(EndPoint, double);
  vtkSetMacro(UseEndPoint, bool);
  vtkGetMacro(UseEndPoint, bool);
  vtkBooleanMacro(UseEndPoint, bool);
  ///@}

  /// Planes cut in the last update (including retries with a larger search ball).
  int GetNumberOfPlanesCut() const { return this->PlanesCut; }
  /// Warnings of the last update (also sent as vtkWarningMacro).
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }

protected:
  vtkLumenSliceCentroids();
  ~vtkLumenSliceCentroids() override = default;

  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  /// RequestData's work on a non-empty input; throws lumen::CancelledError on abort.
  int Centroids(vtkPolyData* input, vtkPolyData* output, const lumen::Progress& progress);

  int Mode = ADAPTIVE;
  double PlaneSpacing = 2.0;
  int NumberOfPlanes = 0;
  int MaximumNumberOfPlanes = 10000;
  double StartPoint[3] = { 0.0, 0.0, 0.0 };
  bool UseStartPoint = false;
  double EndPoint[3] = { 0.0, 0.0, 0.0 };
  bool UseEndPoint = false;

  int PlanesCut = 0;
  std::vector<std::string> Warnings;

private:
  vtkLumenSliceCentroids(const vtkLumenSliceCentroids&) = delete;
  void operator=(const vtkLumenSliceCentroids&) = delete;
};

#endif
