// The unfolded view on screen: its image drawn flat in a renderer (arc length up, angle across,
// one texel per screen cell at any zoom), a screen position turned back into its texel, and the
// image tinted where the wall is still unseen as a fly-through goes on (the same tint
// ComputeUnfoldedView gives, applied to the computed colours, so the coverage can follow the
// camera without casting the view's rays again).
#ifndef lumenUnfoldedDisplay_h
#define lumenUnfoldedDisplay_h

#include "lumenUnfoldedView.h"

#include <vtkSmartPointer.h>

#include <vector>

class vtkImageActor;
class vtkImageData;
class vtkRenderer;

namespace lumen
{
namespace rendering
{

/// The view's colours with every texel whose wall cell is unseen (`seen[cell]` == 0) tinted red.
/// Throws lumen::Error when `seen` has fewer entries than the largest cell id of the view.
vtkSmartPointer<vtkImageData> TintUnseen(
  const UnfoldedView& view, const std::vector<unsigned char>& seen);

/// Sets `renderer` up to show `image` (the view's or TintUnseen's) flat, filling the viewport:
/// parallel projection, no lighting, nearest-texel sampling. Returns the image actor.
vtkSmartPointer<vtkImageActor> ShowUnfoldedImage(vtkImageData* image, vtkRenderer* renderer);

/// The texel under display position (x, y) of `renderer` (VTK display coordinates, origin at the
/// bottom left) showing `view` as ShowUnfoldedImage set it up. False outside the image.
bool PickTexel(
  const UnfoldedView& view, vtkRenderer* renderer, int x, int y, int& column, int& row);

} // namespace rendering
} // namespace lumen

#endif
