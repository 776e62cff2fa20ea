// Pictures and videos of a Scene, offscreen: what `lumen render`, `lumen run`'s view-*.png and
// the viewer's export all call. Files are written atomically (staged, then renamed).
#ifndef lumenSceneExport_h
#define lumenSceneExport_h

#include "lumenProgress.h"
#include "lumenScene.h"

#include <filesystem>

namespace lumen
{
namespace rendering
{

/// `view` rendered offscreen at width x height pixels (RGB, bottom row first). Throws
/// lumen::Error when there is no X display.
vtkSmartPointer<vtkImageData> RenderView(
  const Scene& scene, View view, double arcLength, int width, int height);

/// RenderView written as a PNG at `path`.
void WriteScreenshot(const Scene& scene, View view, double arcLength, int width, int height,
  const std::filesystem::path& path);

///@{
/// The view from inside the lumen at `pose` (the fly-through's camera, anywhere in the lumen).
vtkSmartPointer<vtkImageData> RenderInside(
  const Scene& scene, const CameraPose& pose, int width, int height);
void WriteInsideScreenshot(const Scene& scene, const CameraPose& pose, int width, int height,
  const std::filesystem::path& path);
///@}

struct VideoParameters
{
  int Frames = 300;                ///< frames over the whole path, >= 2
  int Rate = 25;                   ///< frames per second, [1, 120]
  int Width = 640;                 ///< pixels, even
  int Height = 480;                ///< pixels, even
  bool Reverse = false;            ///< fly from the path's end to its start
  std::vector<Keyframe> Keyframes; ///< camera turns along the way (WalkThrough's)
  void Validate() const;
};

/// The walk-through flown from one end of the path to the other, `Frames` evenly spaced in arc
/// length, the camera on the path's frames turned by the keyframes, as an Ogg Theora video at
/// `path` (.ogv). Reports progress per frame and stops at a cancel request, leaving no file.
void WriteWalkThroughVideo(const Scene& scene, const VideoParameters& parameters,
  const std::filesystem::path& path, const Progress& progress = {});

} // namespace rendering
} // namespace lumen

#endif
