// The fluid-level phantom (lumen phantom --fluid-level): gastric fluid (+10 HU) lies in the
// dependent stomach under the gas (-1000 HU); the wall is +40 HU and 4 mm thick, the fat around it
// -100 HU. The truth counts the fluid as lumen. One band [-1100, 25] holds the fat too and leaks
// through the thin wall, so the lumen is two bands, gas and fluid, and - as an ITK-SNAP user
// would - a bubble in the fluid as well (the phantom's seeds.json has one), because the gas-fluid
// interface stops a front grown from the gas.
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenSegmentationTestHelpers.h"

#include <gtest/gtest.h>

#include <iostream>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
/// The phantom's seeds (radius at most 10 mm), without the one named `skip` if given.
SegmentationParameters FluidLevelParameters(
  const phantom::Phantom& ph, const std::string& skip = std::string())
{
  SegmentationParameters p;
  Json seeds = ph.Seeds;
  Json kept = Json::array();
  for (const Json& seed : seeds["seeds"])
  {
    if (skip.empty() || seed.value("name", std::string()) != skip)
    {
      kept.push_back(seed);
    }
  }
  seeds["seeds"] = kept;
  p.Seeds = SegmentationParameters::SeedsFromJson(seeds, "seeds.json");
  for (Seed& seed : p.Seeds)
  {
    seed.Radius = std::min(seed.Radius, 10.0);
  }
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  p.ThresholdLower = -1100.0;
  p.ThresholdUpper = -400.0;
  p.ThresholdBands = { { -15.0, 25.0 } };
  p.ThresholdSmoothness = 8.0;
  p.RegionSigma = 1.5;
  return p;
}
} // namespace

TEST(SegmentationFluidLevel, GasAndFluidBandsWithAFluidSeedHoldTheWholeLumen)
{
  phantom::PhantomParameters pp;
  pp.Size = "small";
  pp.FluidLevel = true;
  const phantom::Phantom ph = phantom::Generate(pp);
  // Fluid: lumen voxels far above gas (the noise is 20 HU).
  std::vector<unsigned char> fluid = test::Flags(ph.Mask);
  const std::vector<unsigned char> dense =
    test::Flags(ph.Volume, [](double hu) { return hu > -500.0; });
  for (size_t i = 0; i < fluid.size(); ++i)
  {
    fluid[i] = fluid[i] && dense[i];
  }

  // seeds.json of a fluid-level phantom has a bubble in the fluid besides those in the gas.
  SegmentationParameters p = FluidLevelParameters(ph);
  const SegmentationParameters gasSeedsOnly = FluidLevelParameters(ph, "gastric fluid");
  ASSERT_EQ(p.Seeds.size(), gasSeedsOnly.Seeds.size() + 1) << "no 'gastric fluid' seed";
  const SegmentationResult dry = Segment(ph.Volume, gasSeedsOnly);
  const SegmentationResult wet = Segment(ph.Volume, p);
  const MaskComparison c = CompareMasks(wet.Mask, ph.Mask);
  const double fluidCovered = test::Coverage(wet.Mask, fluid);
  const double fluidCoveredWithoutSeed = test::Coverage(dry.Mask, fluid);
  std::cout << "fluid level: " << c.ToJson().dump() << " " << wet.Statistics.ToJson().dump()
            << "; fluid covered " << fluidCovered << " (without the fluid seed "
            << fluidCoveredWithoutSeed << ", Dice " << CompareMasks(dry.Mask, ph.Mask).Dice << ")"
            << std::endl;
  // Measured: Dice 0.969, volume +2.6 %, 0.87 of the fluid voxels (0.17 without the fluid seed).
  EXPECT_GE(c.Dice, 0.95);
  EXPECT_LE(std::abs(c.VolumeDifferencePercent), 8.0);
  EXPECT_GE(fluidCovered, 0.8);
  EXPECT_FALSE(wet.Statistics.TouchesVolumeBorder);
  // The gas-fluid interface stops the gas front: the fluid seed is what brings the fluid in.
  EXPECT_LE(fluidCoveredWithoutSeed, 0.5);

  // One band from gas up to fluid holds the fat as well and leaks through the wall.
  SegmentationParameters oneBand = p;
  oneBand.ThresholdUpper = 25.0;
  oneBand.ThresholdBands.clear();
  oneBand.Iterations = 120;
  oneBand.RoiGrow = false;
  const SegmentationResult leak = Segment(ph.Volume, oneBand);
  const MaskComparison l = CompareMasks(leak.Mask, ph.Mask);
  std::cout << "one band [-1100, 25]: " << l.ToJson().dump() << std::endl;
  EXPECT_LT(l.Dice, 0.8); // measured 0.60 within 120 iterations
}
