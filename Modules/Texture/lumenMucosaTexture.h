// A stochastic, tileable, seeded mucosa texture: pink-red tissue with fine mottling and a network
// of darker vessels, made of periodic value noise so the image tiles seamlessly (texture
// coordinates outside [0, 1] repeat it). A stochastic texture has no orientation, which is what
// the lapped patches' random rotations need (the report's §4.3, Figure 4.3).
#ifndef lumenMucosaTexture_h
#define lumenMucosaTexture_h

#include <vtkSmartPointer.h>

#include <cstdint>

class vtkImageData;

namespace lumen
{
namespace texture
{

/// Valid width and height of a generated texture or splotch mask (texels).
constexpr int MinimumMucosaTextureSize = 16;
constexpr int MaximumMucosaTextureSize = 8192;

struct MucosaTextureParameters
{
  int Size = 512;             // width and height in texels, [16, 8192]
  std::uint32_t Seed = 1;     // the same seed gives the same image
  double VesselDensity = 1.0; // vessels per tile scale, (0, 10]
};

/// An RGB, unsigned char image of Size x Size texels. Throws lumen::ParameterError for a
/// parameter out of range.
vtkSmartPointer<vtkImageData> GenerateMucosaTexture(const MucosaTextureParameters& parameters);

/// A splotch alpha mask for overlapping lapped patches (Praun et al.): one unsigned char
/// component, Size x Size, opaque (255) inside `inner` (a fraction of the square's inscribed
/// circle radius, in (0, 1)), fading smoothly to 0 before the circle, along an irregular
/// (noise-perturbed, seeded) edge. Throws lumen::ParameterError for a parameter out of range.
vtkSmartPointer<vtkImageData> GenerateSplotchMask(int size, double inner, std::uint32_t seed = 1);

/// Periodic value noise in [0, 1] at (x, y) in [0, 1)^2 with `period` lattice cells per tile.
double PeriodicNoise(double x, double y, int period, std::uint32_t seed);

} // namespace texture
} // namespace lumen

#endif
