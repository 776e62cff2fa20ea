// The mini-map: the external view, small (the rendering library's ShowMiniMap, drawn from its
// picture), with the path and a marker at the endoscope's position and view direction. It is a
// view of its own beside the 3D view, not a corner of it: the 3D view then draws only the
// endoscope's frame, and while the camera flies the mini-map is redrawn at most ten times a
// second and in at most 0.5 % of the time (TimeBudget, which counts its presentation too), so it
// never eats the fly-through's frame rate.
#ifndef lumenViewerMiniMap_h
#define lumenViewerMiniMap_h

#include "lumenCameraMarker.h"
#include "lumenViewerBudget.h"
#include "lumenViewerRunner.h"

#include <QTimer>
#include <QWidget>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <array>
#include <memory>
#include <optional>

class QVTKOpenGLStereoWidget;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;
class vtkRenderWindow;

namespace lumen
{
namespace viewer
{

class MiniMapView : public QWidget
{
  Q_OBJECT
public:
  explicit MiniMapView(QWidget* parent = nullptr);
  ~MiniMapView() override;

  /// The run's scene (null: nothing shown). The marker stays where it was.
  void SetViews(std::shared_ptr<ViewBundle> views);
  /// Moves the marker: it takes the latest pose when the map is next drawn, so a fast flight
  /// costs one redraw per budget interval, not one per frame.
  void SetPose(const rendering::CameraPose& pose);
  /// Draws now.
  void Render();

  bool HasPicture() const { return this->FromPicture; }
  QVTKOpenGLStereoWidget* GetWidget() const { return this->Widget; }
  vtkRenderWindow* GetRenderWindow() const;
  /// The marker's actor (its user matrix is the pose last drawn).
  vtkActor* GetMarkerActor() const { return this->Marker->GetActor(); }

protected:
  void resizeEvent(QResizeEvent* event) override;

private:
  void MarkDirty();
  /// Draws the map within `budget` if it changed and shows (never more to do after).
  bool RedrawNext(TimeBudget& budget);
  /// Draws the map into a picture of the view's size and shows that behind the marker.
  void MakePicture();

  QVTKOpenGLStereoWidget* Widget;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> Window;
  vtkNew<vtkRenderer> Map;
  vtkNew<vtkRenderer> Over; ///< the marker, on the layer over the map's picture
  std::unique_ptr<rendering::CameraMarker> Marker;
  std::shared_ptr<ViewBundle> Views;
  std::optional<rendering::CameraPose> Pose;
  bool FromPicture = false;
  bool Dirty = false;
  std::array<int, 2> PictureSize{ 0, 0 };
  BudgetedTicks Redraws{ "minimap-redraw-timer", 100, 0.005,
    [this](TimeBudget& budget) { return this->RedrawNext(budget); } };
  QTimer PictureTimer;
};

} // namespace viewer
} // namespace lumen

#endif
