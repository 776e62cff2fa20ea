// The 2D slice views beside the endoscope (the axial, coronal and sagittal views of 3D Slicer
// and ITK-SNAP, which virtual endoscopy workstations keep in step with the endoscope): a slice
// of the volume through the endoscope's position, with a crosshair there and the view direction
// drawn as a line, the segmentation's seed bubbles and the path's end points, the lumen
// surface's outline, and an optional colour overlay (e.g. the speed image) blended on top.
//
// Coordinates: everything is in the volume's physical frame (LPS, mm), as lumen::io reads it:
// the vtkImageData keeps its direction matrix, and the slice is resampled along the patient's
// axes whatever that matrix is (a NIfTI volume's flipped axes, an oblique acquisition). The
// slices are the planes of constant S (axial), P (coronal) and L (sagittal), shown in the
// radiological convention:
//   axial     seen from the feet:        the patient's left on the right, anterior up;
//   coronal   seen from the front:       the patient's left on the right, the head up;
//   sagittal  seen from the patient's left: anterior on the left, the head up.
// The slice is sampled on the volume's own grid along the patient's axes (for a volume whose
// axes are the patient's, every in-plane sample is a voxel centre) and linearly between
// voxels across it; the renderer's camera is a parallel projection looking at the slice.
//
// SetCameraPose is called every frame while flying: it moves the resampled plane (a cheap
// vtkImageReslice on a permutation of the volume's axes; the surface outline is cut from the
// surface's triangles near the plane only) and leaves the rest alone when the slice has not
// moved. BenchmarkViews times it.
#ifndef lumenSliceView_h
#define lumenSliceView_h

#include "lumenWalkThrough.h"

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class vtkActor;
class vtkImageData;
class vtkImageSlice;
class vtkPolyData;
class vtkRenderer;

class vtkLumenSliceOutline;

namespace lumen
{
namespace rendering
{

enum class SliceOrientation
{
  Axial,
  Coronal,
  Sagittal,
};

/// "axial", "coronal", "sagittal".
const char* SliceOrientationName(SliceOrientation orientation);

struct WindowLevel
{
  double Window = 400.0; ///< the range of values spread from black to white, > 0
  double Level = 40.0;   ///< the value shown mid-grey
};

/// "lung" (W 1500 / L -600), "soft-tissue" (400 / 40), "bone" (1800 / 400), all in HU; "auto":
/// the volume's scalar range (for a colour, mask or MR volume). Throws
/// lumen::ParameterError(key, ...) listing the names for an unknown one, and for "auto" without
/// a volume.
WindowLevel WindowLevelPreset(
  const std::string& name, vtkImageData* volume = nullptr, const std::string& key = "window_level");
std::vector<std::string> WindowLevelPresetNames();

class SliceView
{
public:
  /// A view of `volume` (kept by reference; scalar, or three/four-component colour) at the
  /// middle of its range along the orientation's axis. Grey volumes start with "soft-tissue"
  /// when they look like a CT (signed integers with values below -500), else with "auto".
  /// Throws lumen::Error for a null or empty volume.
  SliceView(vtkImageData* volume, SliceOrientation orientation);
  ~SliceView();
  SliceView(const SliceView&) = delete;
  SliceView& operator=(const SliceView&) = delete;

  /// The renderer to add to a render window (its camera, props and background are the view's).
  vtkRenderer* GetRenderer() const;
  SliceOrientation GetOrientation() const { return this->Orientation; }

  ///@{
  /// Window and level of a grey volume (window > 0, else lumen::ParameterError("window")).
  /// Ignored for colour (RGB) volumes, which are shown as their colours.
  void SetWindowLevel(const WindowLevel& windowLevel);
  WindowLevel GetWindowLevel() const;
  bool IsColour() const { return this->Colour; }
  ///@}

  /// Moves the slice so it passes through the camera's position (clamped to the volume), puts
  /// the crosshair there and draws the view direction projected on the slice as a line from it
  /// (CameraLineLength long when the view lies in the slice, shorter as it leaves it, a small
  /// circle when it looks straight through). The camera keeps its pan and zoom unless the
  /// crosshair would leave the picture; then it is centred on the crosshair.
  void SetCameraPose(const CameraPose& pose);

  ///@{
  /// The slice's position: mm along the orientation's axis (S for axial, P for coronal, L for
  /// sagittal), clamped to the range of the volume's voxel centres along it. SetSlicePosition
  /// moves the slice alone (a mouse wheel); the crosshair stays where it is in the plane.
  void SetSlicePosition(double position);
  double GetSlicePosition() const { return this->Position; }
  std::array<double, 2> GetSliceRange() const { return this->Range; }
  /// The sampling step across the slice (the volume's spacing along the axis): one wheel notch.
  double GetSliceSpacing() const { return this->Spacing[2]; }
  ///@}

  /// The world point (mm) on the slice under display pixel (x, y) of the renderer (VTK display
  /// coordinates, origin bottom-left), or nullopt outside the volume (more than half a voxel
  /// beyond the voxel centres) or while the renderer is in no render window.
  std::optional<Eigen::Vector3d> Pick(int displayX, int displayY) const;

  /// Seeds (centre mm, radius mm) as circles where the slice cuts their sphere: radius
  /// sqrt(r^2 - d^2) at a distance d from the centre, none when d >= r.
  void SetSeeds(const std::vector<std::pair<Eigen::Vector3d, double>>& centresAndRadii);
  /// Points (e.g. the path's start and end) as small crosses (MarkerSize wide) where they lie
  /// within MarkerSize of the slice.
  void SetPoints(const std::vector<Eigen::Vector3d>& points);
  /// The lumen surface's outline on the slice (its cut by the slice plane); nullptr: none. The
  /// surface is kept by reference; call again after changing it.
  void SetSurface(vtkPolyData* surface);
  /// A colour overlay, e.g. the segmentation's speed image (0..1) or a mask, resampled on the
  /// slice's grid: red to yellow over its scalar range ([0, 1] when it lies within it), fading
  /// to transparent at the low end, blended at `opacity` ([0, 1], else
  /// lumen::ParameterError("opacity")). nullptr: none.
  void SetOverlay(vtkImageData* image, double opacity = 0.4);

  /// Fits the whole slice in the renderer's viewport (call after the viewport changes shape).
  void ResetCamera();

  ///@{
  /// The slice's axes in the world: right and up on the screen, and the normal toward the viewer.
  const Eigen::Vector3d& GetRight() const { return this->Right; }
  const Eigen::Vector3d& GetUp() const { return this->Up; }
  const Eigen::Vector3d& GetNormal() const { return this->Normal; }
  ///@}

  ///@{
  /// Sizes (mm): the point markers' width (default 4, > 0), the camera line's length (default
  /// 20, > 0) and the crosshair's gap around the camera (default 3, >= 0). Each throws
  /// lumen::ParameterError naming "marker_size", "camera_line_length" or "crosshair_gap".
  void SetMarkerSize(double mm);
  void SetCameraLineLength(double mm);
  void SetCrosshairGap(double mm);
  ///@}

  ///@{
  /// What is drawn, in world coordinates on the slice plane (for tests and exports): the
  /// resampled slice (in the plane's own coordinates: x along GetRight(), y along GetUp()), the
  /// crosshair, the camera line, the seed circles, the point markers and the surface outline.
  vtkImageData* GetSliceImage() const;
  /// The overlay resampled on the slice image's grid (null without an overlay).
  vtkImageData* GetOverlayImage() const;
  vtkPolyData* GetCrosshair() const { return this->Crosshair; }
  vtkPolyData* GetCameraLine() const { return this->CameraLine; }
  vtkPolyData* GetSeedOutlines() const { return this->SeedOutlines; }
  vtkPolyData* GetPointMarkers() const { return this->PointMarkers; }
  vtkPolyData* GetSurfaceOutline() const;
  ///@}

private:
  struct Resampler;

  void BuildGrid(vtkImageData* volume);
  Eigen::Vector3d PlaneOrigin() const;
  void UpdatePlane();
  void UpdateSeeds();
  void UpdatePoints();
  void UpdateCrosshair();
  void FollowCrosshair();

  SliceOrientation Orientation;
  bool Colour = false;
  Eigen::Vector3d Axis, Right, Up, Normal;
  std::array<double, 2> Range{ 0.0, 0.0 };
  /// The slice's rectangle in plane coordinates (along Right and Up): min and max.
  std::array<double, 4> Rectangle{ 0.0, 0.0, 0.0, 0.0 };
  std::array<double, 3> Spacing{ 1.0, 1.0, 1.0 }; ///< along Right, Up and the axis
  double Position = 0.0;
  double LineOffset = 0.05; ///< mm toward the viewer: lines over the image
  double MarkerSize = 4.0;
  double CameraLineLength = 20.0;
  double CrosshairGap = 3.0;

  vtkSmartPointer<vtkImageData> Volume;
  std::unique_ptr<Resampler> Image;
  std::unique_ptr<Resampler> Overlay;
  vtkSmartPointer<vtkLumenSliceOutline> Outline;
  vtkSmartPointer<vtkRenderer> Renderer;
  vtkSmartPointer<vtkImageSlice> ImageSlice;
  vtkSmartPointer<vtkImageSlice> OverlaySlice;

  std::optional<CameraPose> Pose;
  std::vector<std::pair<Eigen::Vector3d, double>> Seeds;
  std::vector<Eigen::Vector3d> Points;
  vtkSmartPointer<vtkPolyData> Crosshair;
  vtkSmartPointer<vtkPolyData> CameraLine;
  vtkSmartPointer<vtkPolyData> SeedOutlines;
  vtkSmartPointer<vtkPolyData> PointMarkers;
  vtkSmartPointer<vtkActor> OutlineActor;
};

} // namespace rendering
} // namespace lumen

#endif
