// The linked slice views: axial, coronal and sagittal slices of the volume (the rendering
// library's SliceView) beside the 3D view, each through the endoscope's position with a
// crosshair there and its view direction drawn. While the camera flies they are redrawn one
// at a time, at most ten times a second and in at most 0.5 % of the time (TimeBudget, which
// counts each redraw's presentation too), so they never eat the 3D view's frame rate. A click
// reports the point (mm) under the mouse; seeds and the path's ends are drawn where they are.
#ifndef lumenViewerSlices_h
#define lumenViewerSlices_h

#include "lumenSliceView.h"
#include "lumenViewerBudget.h"
#include "lumenViewerRunner.h"

#include <QTimer>
#include <QWidget>

#include <vtkSmartPointer.h>

#include <array>
#include <memory>
#include <optional>

class QComboBox;
class QVTKOpenGLStereoWidget;
class vtkGenericOpenGLRenderWindow;
class vtkImageData;
class vtkPolyData;

namespace lumen
{
namespace viewer
{

class SlicePanel : public QWidget
{
  Q_OBJECT
public:
  explicit SlicePanel(QWidget* parent = nullptr);
  ~SlicePanel() override;

  /// The slices to show (built by the runner; null: none). The window and level, the seeds,
  /// the points, the overlay and the camera carry over; a new volume starts at its centre.
  void SetSlices(std::shared_ptr<SliceSet> slices);
  bool HasVolume() const { return this->Set && !this->Set->Views.empty(); }
  vtkImageData* GetVolume() const { return this->Set ? this->Set->Volume.Get() : nullptr; }
  /// The speed image over the slices (null: none).
  void SetOverlay(vtkImageData* image);
  void SetSeeds(const std::vector<std::pair<Eigen::Vector3d, double>>& seeds);
  void SetPoints(const std::vector<Eigen::Vector3d>& points);
  /// Moves the slices to the camera: each slice takes the latest pose when it is next drawn,
  /// so a fast flight costs one move per redraw, not one per frame.
  void SetCameraPose(const rendering::CameraPose& pose);
  void SetWindowLevel(const std::string& preset);

  rendering::SliceView* GetSliceView(rendering::SliceOrientation orientation) const;
  QVTKOpenGLStereoWidget* GetWidget(rendering::SliceOrientation orientation) const;
  /// Draws every slice now.
  void Render();

signals:
  /// A left click at `point` (mm) in one of the slices.
  void PointClicked(double x, double y, double z);

protected:
  void showEvent(QShowEvent* event) override;

private:
  void Click(int index);
  /// Something changed: the slices are redrawn, in turn, as the budget allows.
  void MarkDirty();
  /// Moves slice `i` to the latest pose and draws it.
  void Draw(int i);
  /// Draws the next stale slice within `budget`; true while others are stale.
  bool RedrawNext(TimeBudget& budget);
  /// Draws a tiny volume once, so the slices' shaders are compiled when the window opens and
  /// the first real volume appears without a pause.
  void WarmUp();

  std::array<QVTKOpenGLStereoWidget*, 3> Widgets{};
  std::array<vtkSmartPointer<vtkGenericOpenGLRenderWindow>, 3> Windows;
  std::shared_ptr<SliceSet> Set;
  std::vector<std::pair<Eigen::Vector3d, double>> Seeds;
  std::vector<Eigen::Vector3d> Points;
  vtkSmartPointer<vtkImageData> Overlay;
  std::optional<rendering::CameraPose> Pose;
  QComboBox* WindowLevel;
  BudgetedTicks Redraws{ "slice-redraw-timer", 100, 0.005,
    [this](TimeBudget& budget) { return this->RedrawNext(budget); } };
  bool Dirty = false;
  std::array<bool, 3> Stale{ false, false, false }; ///< to redraw, one per tick
  int Next = 0;
  bool WarmedUp = false;
};

} // namespace viewer
} // namespace lumen

#endif
