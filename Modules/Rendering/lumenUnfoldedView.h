// The unfolded view (virtual dissection, "filet" view) of CT colonography: the lumen cut open
// along the walk-through and laid flat as one image, so the whole wall can be read at a glance
// (Vilanova et al., "Virtual colon unfolding", IEEE Visualization 2001, and the virtual
// dissection views of CT colonography workstations). Row r is path sample r (arc length
// increasing upwards); column c is the angle 360° * c / columns around the path, measured from
// the frame's Normal towards its Binormal. Each texel is the wall point that the ray from the
// sample, perpendicular to the tangent, meets first; it is shaded by the wall's normal (Lambert
// against the ray) and, when a texture and texture coordinates are given, coloured by the
// texture there. A texel can be turned into the endoscope pose that looks at its wall point.
#ifndef lumenUnfoldedView_h
#define lumenUnfoldedView_h

#include "lumenCoverage.h"

#include <vtkSmartPointer.h>

#include <array>
#include <vector>

class vtkImageData;
class vtkPolyData;

namespace lumen
{
namespace rendering
{

class RayCaster;

struct UnfoldedViewParameters
{
  ///@{
  /// Columns: angle samples around the path, [8, 8192]; default 360 (one per degree).
  int AngleSamples = 360;
  /// Longest ray (mm), > 0; 0 means 4 times the largest "Radius" of the path, or the surface's
  /// bounding-box diagonal when the path has no Radius array. Default 0.
  double MaximumDistance = 0.0;
  ///@}

  /// Throws lumen::ParameterError naming "angle_samples" or "maximum_distance".
  void Validate() const;
};

/// Optional inputs of the colours.
struct UnfoldedViewColouring
{
  /// RGB or RGBA unsigned char texture (as lumen::io::ReadTexture gives it); used with the
  /// surface's texture coordinates when both are present.
  vtkImageData* Texture = nullptr;
  /// One 0/1 flag per surface cell (Coverage::GetSeen); when given, unseen wall is tinted red.
  const std::vector<unsigned char>* Seen = nullptr;
};

struct UnfoldedView
{
  /// AngleSamples x path samples x 1. Point data: "Colour" (the scalars, unsigned char RGB),
  /// "HitPoint" (3 doubles, mm; NaN where the ray met no wall), "CellId" (vtkIdType, -1 where
  /// none), "Distance" (double, mm from the path sample; NaN where none).
  vtkSmartPointer<vtkImageData> Image;
  int Columns = 0;
  int Rows = 0;
  /// Per row: the path sample, its tangent and arc length (mm).
  std::vector<std::array<double, 3>> Origins;
  std::vector<std::array<double, 3>> Tangents;
  std::vector<double> ArcLengths;
};

/// Computes the unfolded view with `caster` built on `surface` (kept by the caller so that
/// repeated views reuse its locators). Throws lumen::ParameterError for bad parameters and
/// lumen::Error for a path without points or Tangent, or a Seen of the wrong size.
UnfoldedView ComputeUnfoldedView(const RayCaster& caster, vtkPolyData* surface, vtkPolyData* path,
  const UnfoldedViewParameters& parameters = {}, const UnfoldedViewColouring& colouring = {});

/// The same with a caster made for this call.
UnfoldedView ComputeUnfoldedView(vtkPolyData* surface, vtkPolyData* path,
  const UnfoldedViewParameters& parameters = {}, const UnfoldedViewColouring& colouring = {});

/// The endoscope pose that looks at the wall point of texel (column, row): from the row's path
/// sample towards the hit point, view-up along the path's tangent (the image's up). False when
/// the texel's ray met no wall; throws lumen::ParameterError ("texel") for indices outside.
bool TexelPose(const UnfoldedView& view, int column, int row, ViewPose& pose);

} // namespace rendering
} // namespace lumen

#endif
