// The mucosa texture generator: tileable, seeded, pink-red, with vessels.
#include "lumenError.h"
#include "lumenMucosaTexture.h"

#include <vtkImageData.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace lumen::texture;

TEST(MucosaTexture, IsTileableSeededAndReddish)
{
  MucosaTextureParameters p;
  p.Size = 128;
  auto a = GenerateMucosaTexture(p);
  auto b = GenerateMucosaTexture(p);
  p.Seed = 2;
  auto c = GenerateMucosaTexture(p);
  int dims[3];
  a->GetDimensions(dims);
  EXPECT_EQ(dims[0], 128);
  EXPECT_EQ(a->GetNumberOfScalarComponents(), 3);
  const auto* pa = static_cast<unsigned char*>(a->GetScalarPointer());
  const auto* pb = static_cast<unsigned char*>(b->GetScalarPointer());
  const auto* pc = static_cast<unsigned char*>(c->GetScalarPointer());
  const size_t n = 128 * 128 * 3;
  EXPECT_TRUE(std::equal(pa, pa + n, pb));
  EXPECT_FALSE(std::equal(pa, pa + n, pc));
  // Tileable: the jump across the wrap-around seam is no larger than between inner neighbours.
  double seam = 0.0, inner = 0.0, red = 0.0, green = 0.0;
  for (int j = 0; j < 128; ++j)
  {
    for (int ch = 0; ch < 3; ++ch)
    {
      seam += std::abs(pa[3 * (j * 128 + 127) + ch] - pa[3 * (j * 128 + 0) + ch]);
      inner += std::abs(pa[3 * (j * 128 + 64) + ch] - pa[3 * (j * 128 + 63) + ch]);
      seam += std::abs(pa[3 * (127 * 128 + j) + ch] - pa[3 * (0 * 128 + j) + ch]);
      inner += std::abs(pa[3 * (64 * 128 + j) + ch] - pa[3 * (63 * 128 + j) + ch]);
    }
  }
  EXPECT_LT(seam, 2.0 * inner + 128);
  for (size_t i = 0; i < 128 * 128; ++i)
  {
    red += pa[3 * i];
    green += pa[3 * i + 1];
  }
  EXPECT_GT(red, 1.5 * green);
  EXPECT_THROW(GenerateMucosaTexture(MucosaTextureParameters{ 4, 1, 1.0 }), lumen::ParameterError);
}

TEST(MucosaTexture, PeriodicNoiseWrapsExactly)
{
  for (double y : { 0.1, 0.5, 0.93 })
  {
    EXPECT_NEAR(PeriodicNoise(0.0, y, 8, 3), PeriodicNoise(1.0, y, 8, 3), 1e-12);
    EXPECT_NEAR(PeriodicNoise(y, 0.0, 8, 3), PeriodicNoise(y, 1.0, 8, 3), 1e-12);
  }
}
