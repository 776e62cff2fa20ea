// Where the endoscope is, seen from outside: a small frustum with its apex at the camera,
// opening along the view direction, and a tab on its upper edge showing the camera's up (so a
// roll shows), for the external view and the mini-map. The mini-map is a light copy of the
// external view for a corner viewport: the decimated model (translucent, so the marker inside
// shows through) and the path, no bones. The mini-map does not change as the endoscope moves, so
// it can be drawn once into a picture and shown behind the marker: a frame then draws one
// textured rectangle and the marker instead of the model.
#ifndef lumenCameraMarker_h
#define lumenCameraMarker_h

#include "lumenWalkThrough.h"

#include <vtkSmartPointer.h>

class vtkActor;
class vtkImageData;
class vtkRenderer;

namespace lumen
{
namespace rendering
{

class Scene;

class CameraMarker
{
public:
  /// `size`: the frustum's length along the view (mm), > 0, else lumen::ParameterError("size").
  /// Its far end is 1.2 x size wide (about a 60 degree view); yellow, the up tab red.
  explicit CameraMarker(double size = 5.0);
  ~CameraMarker();
  CameraMarker(const CameraMarker&) = delete;
  CameraMarker& operator=(const CameraMarker&) = delete;

  /// The actor to add to a renderer (one marker can be in several renderers of one window).
  vtkActor* GetActor() const;
  /// Puts the apex at the pose's position, the axis along its direction and the tab on its up.
  void SetPose(const CameraPose& pose);
  double GetSize() const { return this->Size; }

private:
  double Size;
  vtkSmartPointer<vtkActor> Actor;
};

/// Sets `renderer` up as the mini-map of `scene`: its model at 35 % opacity (front faces only)
/// and its path, seen from the front (anterior) with the head up, like the external view, on a
/// dark background. Add a CameraMarker's actor to it to show the endoscope.
void ShowMiniMap(const Scene& scene, vtkRenderer* renderer);

/// The mini-map of `scene` as ShowMiniMap draws it (model, path and background, no marker),
/// rendered offscreen into a width x height picture (RGB). Throws lumen::Error when there is no
/// display, lumen::ParameterError("size") for a size outside [1, 16384].
vtkSmartPointer<vtkImageData> RenderMiniMapPicture(const Scene& scene, int width, int height);

/// Sets `renderer` (in a window) up as ShowMiniMap does (the same camera), but showing
/// `picture` (from RenderMiniMapPicture at the renderer's size in pixels) with the model and the
/// path hidden, and puts `over` on the next layer of the window with the same viewport and
/// camera: add a CameraMarker's actor to `over`, and it is drawn over the picture where the live
/// mini-map would show it. Drawing the picture rebuilds nothing from frame to frame. Throws
/// lumen::Error when `renderer` is in no window or `over` is null or `renderer`.
void ShowMiniMapPicture(
  const Scene& scene, vtkRenderer* renderer, vtkImageData* picture, vtkRenderer* over);

} // namespace rendering
} // namespace lumen

#endif
