// vtkLumenSegmentation: the segmentation stage (lumen::segmentation::Segment: a speed image, the
// seeds' bubbles flooded to the wall, level-set evolution in a growing box) as a
// vtkImageAlgorithm. Input 0: the volume (scalar; RGB for "cluster" mode), in its physical frame.
// Output 0: the mask (unsigned char 0/1), output 1: the level set (float, negative inside), both
// on the input's grid with its origin, spacing and direction.
//
// Every parameter is a property (defaults and ranges: lumen::segmentation::SegmentationParameters,
// the "segmentation" section of run.json) and crosses as that JSON too: SetParametersJSON takes a
// whole run.json or the section alone, GetParametersJSON gives the section, so a script and
// `lumen segment --config` reproduce each other.
//
// Error policy: an empty input gives empty outputs. Bad parameters (a value out of range, no seed,
// a seed outside the volume) and data the stage cannot segment: vtkErrorMacro with the stage's
// message, which names the parameter by its run.json key, and the request fails. Progress is
// reported as the stage reports it (at least every 0.25 s); SetAbortExecute(1), from a
// ProgressEvent observer or another thread, stops it within 0.5 s and leaves empty outputs.
#ifndef vtkLumenSegmentation_h
#define vtkLumenSegmentation_h

#include "vtkLumenFiltersModule.h"

#include <vtkImageAlgorithm.h>

#include <memory>
#include <string>

class vtkImageData;

class VTKLUMENFILTERS_EXPORT vtkLumenSegmentation : public vtkImageAlgorithm
{
public:
  static vtkLumenSegmentation* New();
  vtkTypeMacro(vtkLumenSegmentation, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Speed image: "edge" (default, geodesic active contour), "threshold" or "cluster".
  void SetMode(const std::string& mode);
  std::string GetMode();
  ///@}

  ///@{
  /// A speed or probability image file (run.json's "speed_image"; default empty: the speed is
  /// computed) that replaces the mode's speed: values all in [0, 1] are a probability p, used as
  /// 2p - 1; else values in [-1, 1] are a speed, used as they are. Resampled onto the input's
  /// grid when its grid differs. A file that cannot be used fails the update with an error
  /// naming it.
  void SetSpeedImage(const std::string& file);
  std::string GetSpeedImage();
  ///@}

  ///@{
  /// Level-set weights (defaults: the report's 1.0, 0.2, 5.0). Propagation in [-100, 100],
  /// curvature and advection in [0, 100].
  void SetPropagation(double value);
  double GetPropagation();
  void SetCurvature(double value);
  double GetCurvature();
  void SetAdvection(double value);
  double GetAdvection();
  ///@}

  /// Sets the three weights from a preset: "report", "itksnap-edge" or "itksnap-region". False
  /// (and an error naming the presets) for an unknown one.
  bool ApplyPreset(const std::string& preset);

  ///@{
  /// Stopping: iteration limit (default 800, >= 1), RMS change (default 0.002, >= 0) and the
  /// inside volume's change over 20 iterations (default 0.002, [0, 1]).
  void SetIterations(int value);
  int GetIterations();
  void SetRmsThreshold(double value);
  double GetRmsThreshold();
  void SetVolumeTolerance(double value);
  double GetVolumeTolerance();
  ///@}

  ///@{
  /// Edge speed: Gaussian sigma (mm, default 1, [0.1, 20]), contrast (default 0.04, (0, 1]) and
  /// exponent (default 3, [1, 10]).
  void SetEdgeSigma(double value);
  double GetEdgeSigma();
  void SetEdgeContrast(double value);
  double GetEdgeContrast();
  void SetEdgeExponent(double value);
  double GetEdgeExponent();
  ///@}

  ///@{
  /// Threshold speed: the band [lower, upper] (defaults -1200, -400: gas in CT) and its ramp
  /// (default 50, > 0).
  void SetThresholdLower(double value);
  double GetThresholdLower();
  void SetThresholdUpper(double value);
  double GetThresholdUpper();
  void SetThresholdSmoothness(double value);
  double GetThresholdSmoothness();
  ///@}

  ///@{
  /// Working box margin around the seeds (mm, default 30, > 0) and isotropic resampling before
  /// segmenting (mm, default 0: off, else [0.1, 20]).
  void SetRoiMargin(double value);
  double GetRoiMargin();
  void SetResampleMm(double value);
  double GetResampleMm();
  ///@}

  ///@{
  /// The widest gap (mm) between two pieces the seeds lie in that a second front may join
  /// (region speeds; a stretch narrowed to a thin channel can stop the first front). Default 0:
  /// off, else in (0, 100]; the colon organ preset sets 20.
  void SetJoinGapMm(double value);
  double GetJoinGapMm();
  ///@}

  ///@{
  /// Seeds: bubbles of the initial level set, centre in mm (the volume's physical frame) and
  /// radius in mm (> 0). At least one is needed.
  void AddSeed(double x, double y, double z, double radius);
  void RemoveAllSeeds();
  int GetNumberOfSeeds();
  ///@}

  /// Replaces the seeds with those of a seeds.json (`lumen phantom`'s, or
  /// vtkLumenPhantomSource::GetSeedsJSON): its "seeds" list of {"point", "radius"}. False (an
  /// error naming the entry, the seeds unchanged) on a bad one.
  bool SetSeedsJSON(const char* json);

  ///@{
  /// Threads of the ITK filters inside (0, the default: ITK's choice). The result does not
  /// depend on it.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// All parameters as the "segmentation" section of run.json. SetParametersJSON accepts a
  /// whole run.json or the section alone, is strict (an unknown key or a wrong type is an error
  /// naming it) and returns false, changing nothing, on an error.
  bool SetParametersJSON(const char* json);
  std::string GetParametersJSON();
  ///@}

  /// After an update: voxels, volume (mL), iterations, convergence, the final box and timings,
  /// as the JSON `lumen segment` prints.
  std::string GetStatisticsJSON();

  /// Output 1, the level set.
  vtkImageData* GetLevelSetOutput();

  /// Also cancels a running segmentation (its lumen::Progress), from any thread.
  void SetAbortExecute(vtkTypeBool abort) override;

protected:
  vtkLumenSegmentation();
  ~vtkLumenSegmentation() override;

  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfThreads = 0;

private:
  vtkLumenSegmentation(const vtkLumenSegmentation&) = delete;
  void operator=(const vtkLumenSegmentation&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
