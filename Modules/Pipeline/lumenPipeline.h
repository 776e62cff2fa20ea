// The pipeline layer: the functions that execute one stage or a whole run, with every policy of
// a run (the phantom's own seeds, path ends and segmentation mode for its modality; the path's
// retry over coarser plane spacings), so that `lumen run`, each single-stage command and the
// viewer give the same result for the same parameters. Each stage reports progress, honours
// cancel between and inside its steps (lumen::CancelledError), and hands back its results in
// memory; WriteStageOutputs writes them under the file names `lumen run` uses. No Qt here.
#ifndef lumenPipeline_h
#define lumenPipeline_h

#include "lumenProgress.h"
#include "lumenRunParameters.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lumen
{
namespace pipeline
{

/// The stages of a run, in order.
enum class Stage
{
  Source,       ///< the phantom generated, or the user's volume read
  Segmentation, ///< mask and level set
  Surface,      ///< lumen surface and its model-view copy
  Texture,      ///< lapped texture coordinates (skipped when Texture.Enabled is false)
  Path,         ///< slice centroids and the walk-through path
  Evaluation,   ///< the phantom only: comparison with its exact ground truth
};
const char* StageName(Stage stage);

/// Everything a run produced, in memory.
struct RunResult
{
  vtkSmartPointer<vtkImageData> Volume;
  std::optional<phantom::Phantom> Truth; ///< the phantom's ground truth
  segmentation::SegmentationResult Segmentation;
  surface::SurfaceResult Surface;
  std::optional<texture::TextureStageResult> Texture;
  vtkSmartPointer<vtkImageData> TextureImage; ///< the image the coordinates map into
  path::PathResult Path;
  Json Evaluation; ///< the phantom only: segmentation, path and texture against the truth
};

/// The path with the run's spacing policy. The march is sensitive to planes much closer than the
/// mesh's own resolution (a staircase of voxel-sized facets swings the running direction), so it
/// tries the configured spacing, then coarser ones (from twice the mean edge length up to three
/// times that), and keeps the first path that passes the clearance check. `parameters` gets the
/// spacing that was used. `meanEdgeLength` <= 0: the mean length of the triangles' sides of
/// `surface` (as a run and `lumen path` both measure it). On a surface of several components the
/// path runs in the one path::PathComponent picks, said in a warning and in the result's.
path::PathResult ComputePathWithRetry(vtkPolyData* surface, path::PathParameters& parameters,
  double meanEdgeLength = 0.0, const Progress& progress = {});

/// Generates the phantom or reads the user's volume, and fills in what the phantom brings: its
/// seeds and path ends when none are set, and, unless SegmentationModeChosen, cluster speed for
/// the colour phantom and the gas-and-fluid bands for the fluid-level one.
RunResult LoadSource(RunParameters& parameters, const Progress& progress = {});

///@{
/// One stage of a run on the results of the stages before it. Each takes the run's parameters
/// (the surface seed defaults to the first segmentation seed, the path's spacing records the one
/// used) and stores its result in `result`.
void RunSegmentationStage(
  const RunParameters& parameters, RunResult& result, const Progress& progress = {});
void RunSurfaceStage(RunParameters& parameters, RunResult& result, const Progress& progress = {});
void RunTextureStage(
  const RunParameters& parameters, RunResult& result, const Progress& progress = {});
void RunPathStage(RunParameters& parameters, RunResult& result, const Progress& progress = {});
void RunEvaluationStage(
  const RunParameters& parameters, RunResult& result, const Progress& progress = {});
///@}

/// Hooks for a caller that shows a run as it goes. Begin gives the progress a stage reports to
/// (its cancel flag stops the run); End is called as soon as the stage's results exist.
struct RunCallbacks
{
  std::function<Progress(Stage)> Begin;
  std::function<void(Stage, const RunParameters&, const RunResult&)> End;
};

/// The stages after the source, in order, on `result` from LoadSource: segmentation, surface,
/// texture (when enabled), path, and the evaluation on the phantom.
void RunStages(RunParameters& parameters, RunResult& result, const RunCallbacks& callbacks = {});

/// LoadSource, then RunStages.
RunResult ExecuteRun(RunParameters& parameters, const RunCallbacks& callbacks = {});

/// The files of `stage`, written atomically into `folder` under the names `lumen run` uses
/// (never over one of `inputs`), with a line saying what each is. Source: volume.nrrd (and the
/// phantom's truth files); Segmentation: mask.nrrd, levelset.nrrd; Surface: surface.vtp,
/// surface-model.vtp; Texture: surface-textured.vtp, surface-texture.png; Path: centroids.vtp,
/// path.vtp; Evaluation: evaluation.json. run.json is WriteRunParameters'.
std::vector<std::pair<std::string, std::string>> WriteStageOutputs(Stage stage,
  const RunParameters& parameters, const RunResult& result, const std::filesystem::path& folder,
  const std::vector<std::filesystem::path>& inputs = {});

/// Writes folder/run.json (the effective parameters, `lumen run --config` reproduces the run).
void WriteRunParameters(const RunParameters& parameters, const std::filesystem::path& folder);

/// Every file name WriteStageOutputs and WriteRunParameters may write.
std::vector<std::string> RunOutputNames();

} // namespace pipeline
} // namespace lumen

#endif
