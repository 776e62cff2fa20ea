// vtkLumenRun: a whole run (lumen::pipeline::ExecuteRun, what `lumen run` computes: source,
// segmentation, surface, texture, path and, on the phantom, the evaluation against its ground
// truth) as a VTK source, parameters as run.json. Outputs: 0 the volume, 1 the mask (images),
// 2 the surface, 3 the lapped-textured surface (empty when the texture is disabled), 4 the slice
// centroids, 5 the path (poly data). A user's volume is read when the pipeline asks for the
// outputs' information (UpdateInformation, as a reader reads its header), so image filters
// downstream see its grid. Files are not written; `lumen run --config` on GetParametersJSON's
// text reproduces the run.
//
// Error policy: bad parameters or a failing stage: vtkErrorMacro with the stage's message (a
// parameter named by its run.json key), the request fails and the outputs are empty. Progress
// covers the whole run (ProgressText names the running stage); SetAbortExecute(1) stops the
// running stage within 0.5 s and leaves empty outputs.
#ifndef vtkLumenRun_h
#define vtkLumenRun_h

#include "vtkLumenFiltersModule.h"

#include <vtkImageAlgorithm.h>

#include <memory>
#include <string>

class vtkPolyData;

class VTKLUMENFILTERS_EXPORT vtkLumenRun : public vtkImageAlgorithm
{
public:
  static vtkLumenRun* New();
  vtkTypeMacro(vtkLumenRun, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum OutputPorts
  {
    VOLUME = 0,
    MASK = 1,
    SURFACE = 2,
    TEXTURED_SURFACE = 3,
    CENTROIDS = 4,
    PATH = 5
  };

  ///@{
  /// The run's parameters as run.json (strict: an unknown key or a wrong type is an error naming
  /// it; false and nothing changed then). Default: `lumen run phantom`'s. After an update,
  /// GetParametersJSON gives the effective ones (the phantom's seeds and path ends, the plane
  /// spacing the path used), as `lumen run` saves them.
  bool SetParametersJSON(const char* json);
  std::string GetParametersJSON();
  ///@}

  /// After an update on the phantom: evaluation.json (Dice, path error, texture coverage), else
  /// "null".
  std::string GetEvaluationJSON();

  /// After an update: the image the textured surface's coordinates map into.
  vtkImageData* GetTextureImage();

  vtkPolyData* GetPolyDataOutput(int port);

  /// Also cancels the running stage (its lumen::Progress), from any thread.
  void SetAbortExecute(vtkTypeBool abort) override;

protected:
  vtkLumenRun();
  ~vtkLumenRun() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkLumenRun(const vtkLumenRun&) = delete;
  void operator=(const vtkLumenRun&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
