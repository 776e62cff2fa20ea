#include "lumenMucosaTexture.h"

#include "lumenError.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumen
{
namespace texture
{
namespace
{

// A hash of a lattice point to [0, 1) (integer mixing, no state).
double Hash(int x, int y, std::uint32_t seed)
{
  std::uint32_t h = seed * 0x9E3779B9u ^ static_cast<std::uint32_t>(x) * 0x85EBCA6Bu ^
    static_cast<std::uint32_t>(y) * 0xC2B2AE35u;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return (h & 0xFFFFFFu) / 16777216.0;
}

double Smooth(double t)
{
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

double Fbm(double x, double y, int period, int octaves, std::uint32_t seed)
{
  double sum = 0.0, weight = 0.5, total = 0.0;
  for (int o = 0; o < octaves; ++o)
  {
    sum += weight * PeriodicNoise(x, y, period << o, seed + 101u * o);
    total += weight;
    weight *= 0.5;
  }
  return sum / total;
}

unsigned char Byte(double v)
{
  return static_cast<unsigned char>(std::clamp(std::lround(v * 255.0), 0L, 255L));
}

} // namespace

double PeriodicNoise(double x, double y, int period, std::uint32_t seed)
{
  const double fx = x * period, fy = y * period;
  const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  const double tx = Smooth(fx - ix), ty = Smooth(fy - iy);
  auto lattice = [&](int i, int j)
  { return Hash(((i % period) + period) % period, ((j % period) + period) % period, seed); };
  const double a = lattice(ix, iy), b = lattice(ix + 1, iy);
  const double c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

vtkSmartPointer<vtkImageData> GenerateMucosaTexture(const MucosaTextureParameters& p)
{
  if (p.Size < MinimumMucosaTextureSize || p.Size > MaximumMucosaTextureSize)
  {
    throw lumen::ParameterError(
      "texture size " + std::to_string(p.Size) + " is outside [16, 8192] texels");
  }
  if (!(p.VesselDensity > 0.0 && p.VesselDensity <= 10.0))
  {
    throw lumen::ParameterError("vessel density must be in (0, 10]");
  }
  const int n = p.Size;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* pixels = static_cast<unsigned char*>(image->GetScalarPointer());
  const int vesselPeriod = std::max(2, static_cast<int>(std::lround(4 * p.VesselDensity)));
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      const double x = (i + 0.5) / n, y = (j + 0.5) / n;
      // Mottled tissue: low-frequency tone plus fine grain.
      const double tone = Fbm(x, y, 4, 4, p.Seed);
      const double grain = Fbm(x, y, 32, 3, p.Seed + 7u);
      // Vessels: the zero crossings of a domain-warped noise, thin and branching.
      const double wx = x + 0.08 * (Fbm(x, y, 4, 2, p.Seed + 13u) - 0.5);
      const double wy = y + 0.08 * (Fbm(x, y, 4, 2, p.Seed + 17u) - 0.5);
      const double v1 =
        Fbm(wx - std::floor(wx), wy - std::floor(wy), vesselPeriod, 4, p.Seed + 23u);
      const double v2 = Fbm(x, y, 2 * vesselPeriod, 3, p.Seed + 29u);
      const double ridge1 = std::pow(std::max(0.0, 1.0 - std::abs(v1 - 0.5) * 28.0), 2.0);
      const double ridge2 = std::pow(std::max(0.0, 1.0 - std::abs(v2 - 0.5) * 40.0), 2.0);
      const double vessel = std::min(1.0, ridge1 + 0.6 * ridge2);
      const double shade = 0.78 + 0.3 * (tone - 0.5) + 0.18 * (grain - 0.5);
      double r = 0.86 * shade, g = 0.42 * shade, b = 0.40 * shade;
      r += (0.55 - r) * 0.75 * vessel;
      g += (0.10 - g) * 0.75 * vessel;
      b += (0.16 - b) * 0.75 * vessel;
      unsigned char* px = pixels + 3 * (static_cast<size_t>(j) * n + i);
      px[0] = Byte(r);
      px[1] = Byte(g);
      px[2] = Byte(b);
    }
  }
  image->GetPointData()->GetScalars()->SetName("RGB");
  return image;
}

vtkSmartPointer<vtkImageData> GenerateSplotchMask(int size, double inner, std::uint32_t seed)
{
  if (size < MinimumMucosaTextureSize || size > MaximumMucosaTextureSize)
  {
    throw lumen::ParameterError(
      "splotch mask size " + std::to_string(size) + " is outside [16, 8192] texels");
  }
  if (!(inner > 0.0 && inner < 1.0))
  {
    throw lumen::ParameterError("splotch mask inner radius must be in (0, 1)");
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(size, size, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* pixels = static_cast<unsigned char*>(image->GetScalarPointer());
  // The fade runs from `inner` to just inside the circle; the edge wobbles by up to a third of
  // the fade's width either way, never into the opaque core.
  const double outer = 0.97;
  const double wobble = (outer - inner) / 3.0;
  for (int j = 0; j < size; ++j)
  {
    for (int i = 0; i < size; ++i)
    {
      const double x = (i + 0.5) / size, y = (j + 0.5) / size;
      const double r = 2.0 * std::hypot(x - 0.5, y - 0.5);
      const double edge = wobble * (Fbm(x, y, 6, 2, seed + 31u) - 0.5) * 2.0;
      const double a = inner + wobble, b = outer - wobble;
      const double t = std::clamp((r + edge - a) / (b - a), 0.0, 1.0);
      pixels[static_cast<size_t>(j) * size + i] = Byte(1.0 - Smooth(t));
    }
  }
  image->GetPointData()->GetScalars()->SetName("Alpha");
  return image;
}

} // namespace texture
} // namespace lumen
