// The pipeline panel: one section per stage, each widget bound to a member of the stage's
// parameter struct (lumen::pipeline::RunParameters, the struct `lumen run` and run.json use), so
// the window adds no parameter of its own and checks nothing itself: RunParameters::Validate
// says what is wrong, naming the key. Seeds and the path's ends are placed by clicking in the
// slice views (the window asks GetPickMode what a click means).
#ifndef lumenViewerPanel_h
#define lumenViewerPanel_h

#include "lumenPipeline.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace lumen
{
namespace viewer
{

/// What a click in a slice view places.
enum class PickMode
{
  Navigate, ///< moves the endoscope there (when inside the lumen)
  Seed,     ///< adds a segmentation seed of the panel's seed radius
  Start,    ///< the path's start
  End,      ///< the path's end
};

class PipelinePanel : public QWidget
{
  Q_OBJECT
public:
  explicit PipelinePanel(QWidget* parent = nullptr);

  /// Shows `parameters` in the widgets (no signal is sent).
  void SetParameters(const pipeline::RunParameters& parameters);
  const pipeline::RunParameters& GetParameters() const { return this->Parameters; }

  PickMode GetPickMode() const;
  void SetPickMode(PickMode mode);
  /// Applies a click of the pick mode at `point` (mm): adds a seed, sets the start or the end.
  void PlacePoint(const std::array<double, 3>& point);
  void ClearSeeds();

  /// Enables the run buttons (false while a stage runs).
  void SetRunning(bool running);

signals:
  /// The user asked to run from `stage` to the end.
  void RunRequested(int stage);
  void CancelRequested();
  /// A parameter changed (the seeds, the ends or a value).
  void ParametersChanged();
  void SpeedPreviewRequested(bool on);

private:
  QWidget* BuildSegmentation();
  QWidget* BuildSurface();
  QWidget* BuildPath();
  QWidget* BuildTexture();
  QPushButton* RunButton(const QString& text, pipeline::Stage stage);
  void Changed();
  void UpdateLabels();

  pipeline::RunParameters Parameters;
  bool Updating = false;

  QComboBox* Mode;
  QComboBox* Organ;
  QComboBox* Preset;
  QDoubleSpinBox* Propagation;
  QDoubleSpinBox* Curvature;
  QDoubleSpinBox* Advection;
  QDoubleSpinBox* Lower;
  QDoubleSpinBox* Upper;
  QSpinBox* Iterations;
  QDoubleSpinBox* RoiMargin;
  QDoubleSpinBox* JoinGap;
  QDoubleSpinBox* SeedRadius;
  QLabel* SeedsLabel;
  QComboBox* Pick;
  QCheckBox* SpeedPreview;

  QSpinBox* Smoothing;
  QDoubleSpinBox* PassBand;
  QSpinBox* ModelTriangles;

  QDoubleSpinBox* PlaneSpacing;
  QDoubleSpinBox* Clearance;
  QDoubleSpinBox* Step;
  QLabel* EndsLabel;

  QCheckBox* TextureEnabled;
  QDoubleSpinBox* PatchSize;

  std::vector<QPushButton*> RunButtons;
  QPushButton* CancelButton;
};

} // namespace viewer
} // namespace lumen

#endif
