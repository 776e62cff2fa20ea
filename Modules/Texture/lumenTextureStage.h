// The texture stage shared by `lumen texture`, `lumen run` and the viewer: lapped texture
// coordinates for a surface (vtkLumenLappedTexture), with the stage's parameters as one
// JSON-backed struct, the filter run through the VTK adapter (progress, cancel, errors), and the
// coverage checked on the result rather than assumed.
#ifndef lumenTextureStage_h
#define lumenTextureStage_h

#include "lumenJson.h"
#include "lumenLappedTexture.h"
#include "lumenMucosaTexture.h"
#include "lumenProgress.h"

#include <vtkSmartPointer.h>

#include <string>

class vtkImageData;
class vtkPolyData;

namespace lumen
{
namespace texture
{

/// What a user sets for the lapped texture; the `texture` section of run.json. The mapping's
/// defaults and valid ranges are LappedTextureParameters' (lumenLappedTexture.h).
struct TextureStageParameters
{
  bool Enabled = true; ///< `lumen run` only: false skips the stage
  double PatchSize = LappedTextureParameters().PatchSize;     ///< mm, patch diameter
  double TexelsPerMm = LappedTextureParameters().TexelsPerMm; ///< texture resolution
  double MaxStretch = LappedTextureParameters().MaxStretch;   ///< stretch that stops growth
  unsigned int Seed = LappedTextureParameters().Seed; ///< patch rotations, generated texture
  int TextureSize = MucosaTextureParameters().Size;   ///< texels of the generated texture

  void Validate() const;
  Json ToJson() const;
  static TextureStageParameters FromJson(const Json& json, const std::string& context);
};

struct TextureStageResult
{
  vtkSmartPointer<vtkPolyData> Mesh; ///< texture coordinates, PatchId, distortion arrays
  long long Triangles = 0;           ///< the input's triangles (each once)
  long long Patches = 0;
  long long OverlayCells = 0; ///< splotch cells drawn over the base triangles (alpha mask)
  long long Flipped = 0;
  long long Degenerate = 0; ///< zero-area triangles (each a patch of its own)
  double Coverage = 0.0;    ///< fraction of triangles with valid coordinates (checked: 1)
  double AreaMean = 0.0, AreaP95 = 0.0, AngleMean = 0.0, AngleP95 = 0.0, WorstPatchAngleP95 = 0.0;
};

/// The default texture: the stochastic, tileable mucosa image made from `parameters`.
vtkSmartPointer<vtkImageData> DefaultTexture(const TextureStageParameters& parameters);

/// Lapped texture coordinates for `mesh` in a `width` x `height` texture. With `alphaMask` (an
/// RGBA image whose alpha is the splotch mask) the patches also overlap their neighbours.
/// Throws lumen::Error naming `what` when the mesh cannot be textured or a triangle is left
/// without coordinates, lumen::CancelledError when cancelled.
TextureStageResult ApplyLappedTexture(vtkPolyData* mesh, int width, int height,
  vtkImageData* alphaMask, const TextureStageParameters& parameters, const Progress& progress,
  const std::string& what);

} // namespace texture
} // namespace lumen

#endif
