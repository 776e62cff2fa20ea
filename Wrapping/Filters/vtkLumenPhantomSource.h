// vtkLumenPhantomSource: the synthetic phantoms (lumen::phantom::Generate: the upper GI tract,
// the airway's bronchial tree or the colon) as a VTK source, with their exact ground truth.
// Output 0: the volume (CT in HU as short, or RGB cryosection colours as unsigned char x3);
// output 1: the truth mask (unsigned char, 1 in the lumen); output 2: the true centreline (the
// upper GI: one polyline with "Radius" and "ArcLength"; the airway and the colon: one polyline
// per branch with the cell array "BranchId" as well). All in the
// physical frame (LPS, mm). GetSeedsJSON gives the phantom's seeds.json (segmentation seeds,
// the path's start and end).
//
// Parameters: lumen::phantom::PhantomParameters, the "phantom" section of run.json, as properties
// and as JSON. Error policy: bad parameters are a vtkErrorMacro naming the parameter and the
// request fails. Progress as the generator reports it; SetAbortExecute(1) leaves empty outputs.
#ifndef vtkLumenPhantomSource_h
#define vtkLumenPhantomSource_h

#include "vtkLumenFiltersModule.h"

#include <vtkImageAlgorithm.h>

#include <memory>
#include <string>

class vtkPolyData;

class VTKLUMENFILTERS_EXPORT vtkLumenPhantomSource : public vtkImageAlgorithm
{
public:
  static vtkLumenPhantomSource* New();
  vtkTypeMacro(vtkLumenPhantomSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// "upper-gi" (default), "airway" or "colon".
  void SetOrgan(const std::string& organ);
  std::string GetOrgan();
  ///@}

  ///@{
  /// The colon only: a stretch of the sigmoid and of the descending colon collapsed to a 3 mm
  /// gas channel (default off).
  void SetCollapsed(bool on);
  bool GetCollapsed();
  ///@}

  ///@{
  /// "small" (default, 96x96x128 at 2.4x2.4x3.125 mm), "medium" (256x256x200) or "large".
  void SetSize(const std::string& size);
  std::string GetSize();
  ///@}

  ///@{
  /// "ct" (default, HU) or "rgb" (cryosection colours).
  void SetModality(const std::string& modality);
  std::string GetModality();
  ///@}

  ///@{
  /// Noise seed (default 1; the same seed gives the same volume) and sigma (default 20, >= 0).
  void SetSeed(unsigned int seed);
  unsigned int GetSeed();
  void SetNoiseHU(double sigma);
  double GetNoiseHU();
  ///@}

  ///@{
  /// Gastric fluid below a horizontal level (default off).
  void SetFluidLevel(bool on);
  bool GetFluidLevel();
  ///@}

  ///@{
  /// All parameters as the "phantom" section of run.json (see vtkLumenSegmentation).
  bool SetParametersJSON(const char* json);
  std::string GetParametersJSON();
  ///@}

  /// After an update: the phantom's seeds.json (the seeds, the path's start and end).
  std::string GetSeedsJSON();

  /// Output 1 (truth mask) and output 2 (true centreline).
  vtkImageData* GetTruthMaskOutput();
  vtkPolyData* GetCenterlineOutput();

  /// Also cancels a running generation (its lumen::Progress), from any thread.
  void SetAbortExecute(vtkTypeBool abort) override;

protected:
  vtkLumenPhantomSource();
  ~vtkLumenPhantomSource() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkLumenPhantomSource(const vtkLumenPhantomSource&) = delete;
  void operator=(const vtkLumenPhantomSource&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
