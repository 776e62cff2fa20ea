// Runs the pipeline's stages off the UI thread, one after another, through the same
// lumen::pipeline calls as `lumen run`, and builds what the views draw (the rendering library's
// Scene, the endoscope's wall collision, the coverage and the unfolded view) there too, so the
// window never waits on an algorithm. Progress and each stage's results reach the UI thread as
// queued signals; Cancel sets the stages' cancel flag (they stop within a fraction of a second)
// and the results of the stages that finished before are kept.
#ifndef lumenViewerRunner_h
#define lumenViewerRunner_h

#include "lumenCollision.h"
#include "lumenCoverage.h"
#include "lumenPipeline.h"
#include "lumenScene.h"
#include "lumenSliceView.h"
#include "lumenUnfoldedView.h"

#include <QObject>
#include <QString>

#include <atomic>
#include <functional>
#include <memory>
#include <thread>

namespace lumen
{
namespace viewer
{

/// What a stage handed back: the run's parameters after it (the spacing the path used, the
/// phantom's seeds) and a shallow copy of the results so far.
struct StageOutput
{
  pipeline::Stage Stage = pipeline::Stage::Source;
  pipeline::RunParameters Parameters;
  pipeline::RunResult Result;
};

/// `result` with its meshes deep-copied. VTK meshes are not safe to read from two threads at
/// once (a cell's points come through a per-mesh buffer, cell links are built on first use), so
/// the worker hands the UI thread copies of the meshes it goes on using; the volume and the
/// images are only read and are shared.
pipeline::RunResult IndependentCopy(const pipeline::RunResult& result);

/// What the views draw for one set of results, built once.
struct ViewBundle
{
  std::shared_ptr<rendering::Scene> Scene;
  std::shared_ptr<rendering::WallCollision> Collision; ///< with a closed surface and a path
  std::shared_ptr<rendering::Coverage> Coverage;       ///< with a path
  std::shared_ptr<rendering::UnfoldedView> Unfolded;   ///< with a path
  std::vector<std::string> Warnings;                   ///< what could not be built, and why
};

/// The three slice views of a volume (axial, coronal, sagittal), with the lumen's outline when
/// there is a surface: building them resamples the volume and indexes the surface, so the
/// worker does it and the window swaps them in.
struct SliceSet
{
  vtkSmartPointer<vtkImageData> Volume;
  vtkSmartPointer<vtkPolyData> Surface;
  std::vector<std::unique_ptr<rendering::SliceView>> Views;
};
std::shared_ptr<SliceSet> BuildSlices(vtkImageData* volume, vtkPolyData* surface);

/// Builds the views of `result` (nothing without a surface). `bones`: the bones of the same
/// volume built before, reused (null: extracted). Throws lumen::CancelledError.
ViewBundle BuildViews(
  const pipeline::RunResult& result, vtkPolyData* bones, const Progress& progress);

class Runner : public QObject
{
  Q_OBJECT
public:
  explicit Runner(QObject* parent = nullptr);
  ~Runner() override;

  /// Runs the stages from `first` to the end on copies of `parameters` and `result` (Source
  /// generates the phantom or reads the volume), then builds the views. False (and nothing
  /// started) while another job runs.
  bool Start(const pipeline::RunParameters& parameters, const pipeline::RunResult& result,
    pipeline::Stage first);
  /// Only builds the views of `result` (a run folder opened from disk).
  bool StartViews(const pipeline::RunResult& result);
  /// Runs `work` in the worker (reading a volume, computing a preview); the function it returns
  /// is then called on the UI thread. A failure reaches Finished with its message.
  bool StartTask(const QString& name, std::function<std::function<void()>(const Progress&)> work);
  /// Asks the running job to stop; Finished follows with cancelled = true.
  void Cancel();
  bool IsRunning() const { return this->Running; }
  /// Waits for the worker to end (the signals it queued are still delivered by the event loop).
  void Wait();

signals:
  void StageStarted(int stage, QString name);
  void Progressed(double fraction, QString what);
  void StageFinished(std::shared_ptr<const lumen::viewer::StageOutput> output);
  void ViewsReady(std::shared_ptr<const lumen::viewer::ViewBundle> views);
  void SlicesReady(std::shared_ptr<lumen::viewer::SliceSet> slices);
  /// ok: every stage ran; otherwise `message` says what failed (empty when cancelled).
  void Finished(bool ok, bool cancelled, QString message);

private:
  bool Launch(std::function<void(const Progress&)> job);
  Progress MakeProgress(const QString& stage);
  /// In the worker: builds the views of `result` and sends them.
  void BuildAndSendViews(const pipeline::RunResult& result);
  /// In the worker: builds the slices of the volume (and surface) and sends them.
  void BuildAndSendSlices(vtkImageData* volume, vtkPolyData* surface);

  std::thread Worker;
  std::atomic<bool> Running{ false };
  std::shared_ptr<std::atomic<bool>> CancelFlag;
  vtkSmartPointer<vtkPolyData> Bones;
  vtkSmartPointer<vtkImageData> BonesVolume; ///< the volume Bones came from
};

} // namespace viewer
} // namespace lumen

#endif
