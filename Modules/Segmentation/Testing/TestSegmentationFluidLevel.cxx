// The fluid-level phantom (lumen phantom --fluid-level): gastric fluid (+10 HU) lies in the
// dependent stomach under the gas (-1000 HU); the wall is +40 HU and 4 mm thick, the fat around it
// -100 HU. The truth counts the fluid as lumen. One band [-1100, 25] holds the fat too and leaks
// through the thin wall, so the lumen is two bands, gas and fluid, and - as an ITK-SNAP user
// would - a bubble in the fluid as well (the phantom's seeds.json has one). The partial-volume
// voxels of the gas-fluid level lie between the two bands; the interface rule of the threshold
// speed (ThresholdInterfaceWidth) counts them as inside, so the gas and fluid fronts meet.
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
  p.ApplyGasAndFluidBands();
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
  // Measured: Dice 0.973, volume +4.2 %, 0.95 of the fluid voxels (0.95 without the fluid seed:
  // the gas front crosses the level; 0.17 before the interface rule). README: Dice 0.973; the
  // bound is the claim less 0.01.
  EXPECT_GE(c.Dice, 0.963);
  EXPECT_LE(std::abs(c.VolumeDifferencePercent), 8.0);
  EXPECT_GE(fluidCovered, 0.8);
  EXPECT_FALSE(wet.Statistics.TouchesVolumeBorder);
  // The gas front crosses the gas-fluid level into the fluid.
  EXPECT_GE(fluidCoveredWithoutSeed, 0.8);

  // The gas and fluid fronts meet: no sheet of missing voxels between them along y (the level is
  // horizontal), where without the partial-volume interface rule the fronts stop a voxel apart.
  SegmentationParameters noInterface = p;
  noInterface.ThresholdInterfaceWidth = 0.0;
  const SegmentationResult apart = Segment(ph.Volume, noInterface);
  const std::vector<unsigned char> truth = test::Flags(ph.Mask);
  int dims[3];
  ph.Mask->GetDimensions(dims);
  const std::array<int, 3> size{ dims[0], dims[1], dims[2] };
  const long long sheet = test::SheetVoxels(test::Flags(wet.Mask), truth, size, 1, 1);
  const long long sheetApart = test::SheetVoxels(test::Flags(apart.Mask), truth, size, 1, 1);
  const long long sheet2 = test::SheetVoxels(test::Flags(wet.Mask), truth, size, 1, 2);
  const long long sheet2Apart = test::SheetVoxels(test::Flags(apart.Mask), truth, size, 1, 2);
  std::cout << "missing truth voxels with the mask on both sides along y: " << sheet
            << " (within 2 voxels " << sheet2 << "); without the interface rule " << sheetApart
            << " (" << sheet2Apart << "), Dice " << CompareMasks(apart.Mask, ph.Mask).Dice
            << std::endl;
  EXPECT_GE(sheetApart, 100);
  // Measured 76 (127) against 353 (463); what is left is at the pool's rim, where the fluid is a
  // voxel or two deep over the wall.
  EXPECT_LE(sheet, sheetApart / 3);
  EXPECT_LE(sheet2, sheet2Apart / 2);

  // One band from gas up to fluid holds the fat as well and leaks through the wall.
  SegmentationParameters oneBand = p;
  oneBand.ThresholdUpper = 25.0;
  oneBand.ThresholdBands.clear();
  oneBand.Iterations = 120;
  oneBand.RoiGrow = false;
  const SegmentationResult leak = Segment(ph.Volume, oneBand);
  const MaskComparison l = CompareMasks(leak.Mask, ph.Mask);
  std::cout << "one band [-1100, 25]: " << l.ToJson().dump() << std::endl;
  // README: 0.60 (measured 0.595 within 120 iterations): a leak, far below the two bands' Dice.
  EXPECT_LT(l.Dice, 0.7);
}
