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
// octave of mottling plus the ridges of a lower-frequency noise as vessels. The hash of a
// lattice point p is h(p) = fract(x y z (x + y + z)) with (x, y, z) = 17 fract(0.3183099 p + 0.1)
// per axis; the eight corners of a cell share their per-axis terms (two values per axis, each
// computed from its own lattice coordinate so that neighbouring cells agree bit for bit: the
// hash magnifies any rounding difference) and their partial products, so a noise costs about
// half of eight separate hashes. (A precomputed noise texture, fetched twice per fragment, was
// slower still on llvmpipe.)
const char* const NoiseFunction = R"(
float lumenNoise(vec3 x)
{
  vec3 i = floor(x);
  vec3 f = x - i;
  f = f * f * (3.0 - 2.0 * f);
  vec3 a = fract(i * 0.3183099 + 0.1);
  vec3 b = fract((i + 1.0) * 0.3183099 + 0.1);
  a *= 17.0;
  b *= 17.0;
  vec4 xy = vec4(a.x, b.x, a.x, b.x) * vec4(a.y, a.y, b.y, b.y);
  vec4 sxy = vec4(a.x, b.x, a.x, b.x) + vec4(a.y, a.y, b.y, b.y);
  vec4 h0 = fract(xy * a.z * (sxy + a.z));
  vec4 h1 = fract(xy * b.z * (sxy + b.z));
  vec4 h = mix(h0, h1, f.z);
  vec2 hy = mix(h.xy, h.zw, f.y);
  return mix(hy.x, hy.y, f.x);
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
  const std::string scale = std::to_string(1.0 / p.FeatureSize);
  const std::string vessel = std::to_string(p.VesselStrength);
  // Both noises per vertex, interpolated, and only the colour functions of them per fragment.
  // On llvmpipe a fragment noise costs a shader block per small triangle whatever its pixel
  // count, which on a mesh of many small triangles costs more than evaluating it per vertex.
  // The noise is then linear across a triangle: a mesh whose triangles are much larger than the
  // feature size shows it smoothed.
  shader->AddVertexShaderReplacement("//VTK::PositionVC::Dec", true,
    std::string("//VTK::PositionVC::Dec\nout vec2 lumenNoiseVC;\n") + NoiseFunction, false);
  shader->AddVertexShaderReplacement("//VTK::PositionVC::Impl", true,
    "//VTK::PositionVC::Impl\n"
    "  {\n"
    "    vec3 q = vertexMC.xyz * " +
      scale +
      ";\n"
      "    lumenNoiseVC = vec2(lumenNoise(q), lumenNoise(q * 0.3 + 5.0));\n"
      "  }\n",
    false);
  shader->AddFragmentShaderReplacement(
    "//VTK::PositionVC::Dec", true, "//VTK::PositionVC::Dec\nin vec2 lumenNoiseVC;\n", false);
  shader->AddFragmentShaderReplacement("//VTK::Color::Impl", true,
    "//VTK::Color::Impl\n"
    "  {\n"
    "    float ridge = 1.0 - abs(2.0 * lumenNoiseVC.y - 1.0);\n"
    "    float vessel = smoothstep(0.93, 0.99, ridge) * " +
      vessel +
      ";\n"
      "    vec3 tissue = vec3(0.86, 0.42, 0.40) * (0.80 + 0.32 * (lumenNoiseVC.x - 0.5));\n"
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
