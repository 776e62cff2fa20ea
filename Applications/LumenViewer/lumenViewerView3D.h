// The 3D view of the window: one QVTKOpenGLStereoWidget that shows the rendering library's views
// of a run — model, external (with the endoscope's marker), fly-through (the endoscope style with
// wall collision), walk-through (the path's frames and keyframes, played by a timer) and the
// unfolded view (the mini-map beside it is MiniMapView). It keeps the coverage of what the
// camera has seen. It only calls lumen::rendering.
#ifndef lumenViewerView3D_h
#define lumenViewerView3D_h

#include "lumenCameraMarker.h"
#include "lumenViewerBudget.h"
#include "lumenViewerRunner.h"
#include "lumenWalkThrough.h"

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <memory>
#include <optional>

class QVTKOpenGLStereoWidget;
class vtkGenericOpenGLRenderWindow;
class vtkImageActor;
class vtkInteractorStyleUser;
class vtkLumenEndoscopeStyle;
class vtkLumenTrackballStyle;
class vtkRenderer;

namespace lumen
{
namespace viewer
{

/// The five views, keys 1 to 5.
enum class ViewMode
{
  Model,
  External,
  FlyThrough,
  WalkThrough,
  Unfolded,
};
const char* ViewModeName(ViewMode mode);

class View3D : public QWidget
{
  Q_OBJECT
public:
  explicit View3D(QWidget* parent = nullptr);
  ~View3D() override;

  /// What to draw (null: nothing). Keeps the view mode when it can, and the walk-through's arc
  /// length; resets the coverage.
  void SetViews(std::shared_ptr<ViewBundle> views);
  bool HasScene() const { return this->Views && this->Views->Scene; }
  bool HasPath() const { return this->Walk != nullptr; }

  /// False (and nothing changes) when the view needs what is not there (a path).
  bool SetMode(ViewMode mode);
  ViewMode GetMode() const { return this->Mode; }

  ///@{
  /// The walk-through: play, pause, speed (mm/s), reverse, scrub to an arc length (mm).
  void Play();
  void Pause();
  bool IsPlaying() const;
  void SetSpeed(double mmPerSecond);
  void SetReverse(bool reverse);
  void ScrubTo(double arcLength);
  double GetArcLength() const;
  double GetPathLength() const;
  /// Advances the walk-through by `seconds` and draws it (what the play timer does each tick).
  void Step(double seconds);
  void SetKeyframes(const std::vector<rendering::Keyframe>& keyframes);
  const std::vector<rendering::Keyframe>& GetKeyframes() const;
  rendering::WalkThrough* GetWalkThrough() { return this->Walk.get(); }
  ///@}

  ///@{
  /// The endoscope: its pose (in the fly-through and the walk-through, the camera; else where it
  /// was last), flying to a pose (switches to the fly-through), or to a point when it is inside
  /// the lumen (false otherwise).
  rendering::CameraPose GetEndoscopePose() const;
  void FlyTo(const rendering::CameraPose& pose);
  bool FlyToPoint(const Eigen::Vector3d& point);
  vtkLumenEndoscopeStyle* GetEndoscopeStyle() const;
  const rendering::WallCollision* GetCollision() const;
  ///@}

  ///@{
  /// Coverage of what the endoscope has seen in the fly-through and walk-through.
  void SetShowSeen(bool show);
  bool GetShowSeen() const { return this->ShowSeen; }
  /// The seen fraction of the wall's area (-1 without coverage).
  double GetCoverage() const;
  /// Flies to a pose that shows the largest unseen patch; false when none is left or reachable.
  bool NextUnseen();
  void ResetCoverage();
  /// Adds the current view to the coverage now (the view does so itself while the camera
  /// moves, at most 10 times a second and in at most 1 % of the time).
  void UpdateCoverage();
  ///@}

  /// Frames per second over the last second of drawing (0 before any).
  double GetFramesPerSecond() const;
  /// Draws now.
  void Render();
  /// Draws once the events queued now are handled (several requests draw once), so a change of
  /// view never holds the event loop for two frames.
  void RequestRender();
  QVTKOpenGLStereoWidget* GetWidget() const { return this->Widget; }
  vtkRenderer* GetRenderer() const { return this->Renderer; }
  vtkRenderWindow* GetRenderWindow() const;
  std::shared_ptr<ViewBundle> GetViews() const { return this->Views; }

signals:
  void ModeChanged(int mode);
  /// SetViews gave the view another run (or none).
  void ViewsChanged();
  /// The endoscope moved or turned (every frame while flying).
  void PoseChanged();
  void CoverageChanged(double fraction);
  void PlayingChanged(bool playing);
  /// The wall stopped the endoscope.
  void Collided();

protected:
  void showEvent(QShowEvent* event) override;

private:
  /// Draws every view of a tiny organ once when the window opens, so the shaders are compiled
  /// before the first real organ arrives and it appears without a pause.
  void WarmUp();
  void ShowMode();
  void AfterRender();
  /// Updates the coverage now if its budget allows, else once it does (with the pose then).
  void ScheduleCoverage();
  void ShowUnfolded();
  void OnUnfoldedClick();
  void PlaceWalkCamera();

  QVTKOpenGLStereoWidget* Widget;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkSmartPointer<vtkLumenTrackballStyle> Trackball;
  vtkSmartPointer<vtkLumenEndoscopeStyle> Endoscope;
  vtkSmartPointer<vtkInteractorStyleUser> Still;
  vtkSmartPointer<vtkImageActor> UnfoldedActor;
  std::unique_ptr<rendering::CameraMarker> Marker;

  std::shared_ptr<ViewBundle> Views;
  std::unique_ptr<rendering::WalkThrough> Walk;
  std::vector<rendering::Keyframe> Keyframes;
  ViewMode Mode = ViewMode::Model;
  rendering::CameraPose Pose; ///< the endoscope's, kept while another view shows
  bool HavePose = false;
  bool ShowSeen = false;
  bool SeenDirty = false;
  bool WarmedUp = false;
  bool RenderRequested = false;

  QTimer PlayTimer;
  QElapsedTimer PlayClock;
  TimeBudget CoverageBudget{ 100, 0.01 };
  QTimer CoverageTimer;
  std::vector<qint64> FrameTimes; ///< ms timestamps of the last frames
  QElapsedTimer FrameClock;
};

} // namespace viewer
} // namespace lumen

#endif
