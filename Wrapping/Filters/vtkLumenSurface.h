// vtkLumenSurface: the surface stage (lumen::surface::ExtractSurface: flying edges at the
// iso-value, the component nearest the seed, windowed-sinc smoothing, outward normals, a
// decimated model-view copy) as a vtkPolyDataAlgorithm. Input 0: a mask (lumen > 0) or a level
// set (lumen < 0), e.g. vtkLumenSegmentation's output 0 or 1. Output 0: the surface in the
// image's physical frame (mm); output 1: its decimated copy (empty when DecimatedTriangles is 0).
//
// Parameters: lumen::surface::SurfaceParameters, the "surface" section of run.json, as properties
// and as JSON (SetParametersJSON takes a whole run.json or the section alone).
//
// Error policy: an empty input gives empty outputs; bad parameters or an image without lumen:
// vtkErrorMacro naming the parameter or the problem, and the request fails. Progress as the stage
// reports it; SetAbortExecute(1) stops it and leaves empty outputs.
#ifndef vtkLumenSurface_h
#define vtkLumenSurface_h

#include "vtkLumenFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <memory>
#include <string>

class VTKLUMENFILTERS_EXPORT vtkLumenSurface : public vtkPolyDataAlgorithm
{
public:
  static vtkLumenSurface* New();
  vtkTypeMacro(vtkLumenSurface, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// What the input image is: "mask" (default) or "levelset".
  void SetInputKind(const std::string& kind);
  std::string GetInputKind();
  ///@}

  ///@{
  /// The iso-value; unset (the default) it is 0.5 for a mask and 0 for a level set.
  void SetIsoValue(double value);
  void UnsetIsoValue();
  double GetIsoValue();
  ///@}

  ///@{
  /// Windowed-sinc smoothing: iterations (default 20, [0, 500], 0: none) and pass band (default
  /// 0.1, (0, 2]).
  void SetSmoothingIterations(int value);
  int GetSmoothingIterations();
  void SetPassBand(double value);
  double GetPassBand();
  ///@}

  ///@{
  /// Triangles of the decimated copy (default 28547; 0: none).
  void SetDecimatedTriangles(int value);
  int GetDecimatedTriangles();
  ///@}

  ///@{
  /// Keep the component nearest to this point (mm); unset (the default): the largest.
  void SetSeed(double x, double y, double z);
  void UnsetSeed();
  bool HasSeed();
  ///@}

  ///@{
  /// All parameters as the "surface" section of run.json (see vtkLumenSegmentation).
  bool SetParametersJSON(const char* json);
  std::string GetParametersJSON();
  ///@}

  /// After an update: the surface's quality report (closed, manifold, components, genus, edge
  /// lengths, area) as JSON.
  std::string GetQualityJSON();

  /// Output 1, the decimated copy.
  vtkPolyData* GetDecimatedOutput();

  /// Also cancels a running extraction (its lumen::Progress), from any thread.
  void SetAbortExecute(vtkTypeBool abort) override;

protected:
  vtkLumenSurface();
  ~vtkLumenSurface() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkLumenSurface(const vtkLumenSurface&) = delete;
  void operator=(const vtkLumenSurface&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
