#include "lumenMucosaShader.h"

#include "lumenError.h"

#include <vtkActor.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkOpenGLVertexBufferObject.h>
#include <vtkShaderProgram.h>
#include <vtkShaderProperty.h>

#include <cmath>
#include <string>

namespace lumen
{
namespace rendering
{
namespace
{

// Value noise on a hashed integer lattice (no textures, cheap on software rasterisers): one
// octave of mottling plus the ridges of a lower-frequency noise as vessels (two noise
// evaluations per fragment; each costs about as much as the rest of VTK's fragment shader on
// llvmpipe, so octaves are kept to a minimum).
const char* const FragmentDeclarations = R"(
in vec3 lumenPositionMC;
float lumenHash(vec3 p)
{
  p = fract(p * 0.3183099 + 0.1);
  p *= 17.0;
  return fract(p.x * p.y * p.z * (p.x + p.y + p.z));
}
float lumenNoise(vec3 x)
{
  vec3 i = floor(x);
  vec3 f = fract(x);
  f = f * f * (3.0 - 2.0 * f);
  return mix(mix(mix(lumenHash(i + vec3(0, 0, 0)), lumenHash(i + vec3(1, 0, 0)), f.x),
                 mix(lumenHash(i + vec3(0, 1, 0)), lumenHash(i + vec3(1, 1, 0)), f.x), f.y),
             mix(mix(lumenHash(i + vec3(0, 0, 1)), lumenHash(i + vec3(1, 0, 1)), f.x),
                 mix(lumenHash(i + vec3(0, 1, 1)), lumenHash(i + vec3(1, 1, 1)), f.x), f.y), f.z);
}
)";

} // namespace

void ApplyMucosaShader(vtkActor* actor, const MucosaShaderParameters& p)
{
  if (!actor)
  {
    throw lumen::ParameterError("mucosa shader: no actor");
  }
  if (!(p.FeatureSize > 0.0) || !std::isfinite(p.FeatureSize))
  {
    throw lumen::ParameterError("mucosa shader: feature size must be a positive number of mm");
  }
  if (!(p.VesselStrength >= 0.0 && p.VesselStrength <= 1.0))
  {
    throw lumen::ParameterError("mucosa shader: vessel strength must be in [0, 1]");
  }
  // The noise is a function of the model coordinates in mm: VTK's automatic shift and scale of
  // the vertex buffer (which makes vertexMC a normalised coordinate) must be off.
  auto* mapper = vtkOpenGLPolyDataMapper::SafeDownCast(actor->GetMapper());
  if (!mapper)
  {
    throw lumen::ParameterError(
      "mucosa shader: set the actor's (OpenGL poly data) mapper before applying the shader");
  }
  vtkShaderProperty* shader = actor->GetShaderProperty();
  RemoveMucosaShader(actor);
  mapper->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::DISABLE_SHIFT_SCALE);
  shader->AddVertexShaderReplacement(
    "//VTK::PositionVC::Dec", true, "//VTK::PositionVC::Dec\nout vec3 lumenPositionMC;\n", false);
  shader->AddVertexShaderReplacement("//VTK::PositionVC::Impl", true,
    "//VTK::PositionVC::Impl\n  lumenPositionMC = vertexMC.xyz;\n", false);
  shader->AddFragmentShaderReplacement("//VTK::PositionVC::Dec", true,
    std::string("//VTK::PositionVC::Dec\n") + FragmentDeclarations, false);
  const std::string scale = std::to_string(1.0 / p.FeatureSize);
  const std::string vessel = std::to_string(p.VesselStrength);
  shader->AddFragmentShaderReplacement("//VTK::Color::Impl", true,
    "//VTK::Color::Impl\n"
    "  {\n"
    "    vec3 q = lumenPositionMC * " +
      scale +
      ";\n"
      "    float mottle = lumenNoise(q);\n"
      "    float ridge = 1.0 - abs(2.0 * lumenNoise(q * 0.3 + 5.0) - 1.0);\n"
      "    float vessel = smoothstep(0.93, 0.99, ridge) * " +
      vessel +
      ";\n"
      "    vec3 tissue = vec3(0.86, 0.42, 0.40) * (0.80 + 0.32 * (mottle - 0.5));\n"
      "    vec3 colour = mix(tissue, vec3(0.50, 0.08, 0.14), vessel);\n"
      "    diffuseColor = colour * diffuseIntensity;\n"
      "    ambientColor = colour * ambientIntensity;\n"
      "  }\n",
    false);
}

void RemoveMucosaShader(vtkActor* actor)
{
  if (!actor)
  {
    return;
  }
  if (auto* mapper = vtkOpenGLPolyDataMapper::SafeDownCast(actor->GetMapper()))
  {
    mapper->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::AUTO_SHIFT_SCALE);
  }
  vtkShaderProperty* shader = actor->GetShaderProperty();
  shader->ClearVertexShaderReplacement("//VTK::PositionVC::Dec", true);
  shader->ClearVertexShaderReplacement("//VTK::PositionVC::Impl", true);
  shader->ClearFragmentShaderReplacement("//VTK::PositionVC::Dec", true);
  shader->ClearFragmentShaderReplacement("//VTK::Color::Impl", true);
}

} // namespace rendering
} // namespace lumen
