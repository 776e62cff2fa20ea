// Drawing a lapped-textured mesh (vtkLumenLappedTexture's output) with plain VTK. Without
// splotches it is one actor with a vtkTexture. With splotches (cell data "Layer"), the Layer 0
// cells (every triangle once) are drawn opaque with the texture's RGB, and the Layer 1 overlay
// cells (triangles repeated with a neighbouring patch's coordinates) on top of them with the RGBA
// texture (RGB + the alpha mask), blended, pulled towards the camera by a polygon offset so they
// win the depth test against the coincident base cells. Where the mask fades, the overlaying
// patch's texture fades into the base patch's, so patch borders do not show.
#ifndef lumenLappedTextureActors_h
#define lumenLappedTextureActors_h

#include <vtkSmartPointer.h>

#include <vector>

class vtkActor;
class vtkImageData;
class vtkPolyData;

namespace lumen
{
namespace rendering
{

/// The RGB texture `rgb` (3 or 4 unsigned char components; a 4th is dropped) with the last
/// component of `mask` (same width and height) as alpha: an RGBA image. Throws lumen::Error
/// naming the problem when the sizes or types do not match.
vtkSmartPointer<vtkImageData> CombineTextureAndMask(vtkImageData* rgb, vtkImageData* mask);

/// The actors that draw `textured` with `texture` (RGB, or RGBA when the mesh has overlays; an
/// RGB texture and an overlaid mesh is an error, as is a mesh without texture coordinates):
/// one actor without a "Layer" array, else the base actor then the overlay actor.
std::vector<vtkSmartPointer<vtkActor>> MakeLappedTextureActors(
  vtkPolyData* textured, vtkImageData* texture);

} // namespace rendering
} // namespace lumen

#endif
