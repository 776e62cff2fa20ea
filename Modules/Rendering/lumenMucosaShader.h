// A solid procedural mucosa texture computed in the renderer's shaders (vtkShaderProperty
// replacements on VTK's OpenGL2 poly data mapper): the colour is a function of the model-space
// position, so it needs no texture coordinates, no preprocessing and has no seams. It is the
// parameterisation-free alternative to the lapped texture (vtkLumenLappedTexture). The noise is
// evaluated per vertex and interpolated (the colour from it per fragment), which is cheapest on
// llvmpipe; on a mesh whose triangles are much larger than the feature size the mottling is
// smoothed across each triangle.
#ifndef lumenMucosaShader_h
#define lumenMucosaShader_h

class vtkActor;

namespace lumen
{
namespace rendering
{

struct MucosaShaderParameters
{
  double FeatureSize = 2.0;    // mm, size of the mottling; vessels are about 4x larger, > 0
  double VesselStrength = 0.8; // how dark the vessels are, [0, 1]
};

/// Installs the shader replacements on the actor (its own shader property) and turns off the
/// vertex buffer's automatic shift and scale on its mapper (the noise needs model coordinates in
/// mm). The actor's mapper must be set first. Throws lumen::ParameterError for parameters out of
/// range or an actor without an OpenGL poly data mapper.
void ApplyMucosaShader(vtkActor* actor, const MucosaShaderParameters& parameters = {});

/// Removes them again (the actor renders as before; the shift and scale back to automatic).
void RemoveMucosaShader(vtkActor* actor);

} // namespace rendering
} // namespace lumen

#endif
