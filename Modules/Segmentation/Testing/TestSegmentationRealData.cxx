// Segmentation on real CT (skipped when the shared data is absent).
//
// Chest: the airway from one seed in the trachea, threshold speed on air with region competition.
// Leak rule: no mask voxel has a 5 mm ball that is mostly lung parenchyma (-900 .. -400 HU), as
// airway lumen is surrounded by its own air and its wall, parenchyma only after a leak; and the
// volume stays within what a trachea and main bronchi hold. Both main bronchi: below the carina
// (the first slice under the seed where the mask splits into two large pieces) the axial slices
// hold one airway section right and one left of the carina.
//
// Abdomen: the stomach from seeds at the deepest points of the reference mask (a model's), gas and
// gastric contents as two threshold bands; Dice against that mask.
#include "lumenError.h"
#include "lumenLeakTexture.h"
#include "lumenSegmentation.h"
#include "lumenSegmentationTestHelpers.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
/// A section of a main bronchus is at least this large (mm^2); smaller pieces are partial volume.
constexpr double MinimumSection = 15.0;
/// The README's Dice of the stomach segmented with the oracle probability map as speed.
constexpr double OracleMapStomachDice = 0.937;
} // namespace

TEST(SegmentationRealData, ChestAirwayPresetReachesBothMainBronchiWithoutLeakingIntoTheLungs)
{
  LUMEN_REQUIRE_SHARED_DATA("chest-ct-dicom");
  auto volume = io::ReadVolume(test::SharedDataDir() / "chest-ct-dicom");
  SegmentationParameters p;
  // The airway preset: threshold speed on lumen air (-1100 .. -930 HU, ramp 20 HU), curvature
  // 0.3, smoothing 0.7 mm, 2000 iterations. Lumen is about -1000 .. -940 HU, parenchyma
  // -880 .. -770: the bound's ramp (-950 .. -910) stays below the parenchyma, and a little
  // curvature and smoothing keep the front out of the partial volume at the tips of the bronchi
  // (-880 leaks there, -700 into the lungs). Converges after about 800 iterations.
  p.ApplyOrgan("airway");
  p.Seeds = { Seed{ { -13.67, 70.4, 35.5 }, 4.0 } }; // trachea, about 4 cm above the carina
  const SegmentationResult r = Segment(volume, p);
  const ImageGeometry g = io::GetGeometry(volume);
  std::cout << "chest airway: " << r.Statistics.ToJson().dump() << std::endl;
  const std::vector<unsigned char> mask = test::Flags(r.Mask);

  // Walk down from the seed's slice: the carina is where the airway first splits in two.
  const int seedSlice = static_cast<int>(std::lround(g.PhysicalToIndex(
    Eigen::Vector3d(p.Seeds[0].Point[0], p.Seeds[0].Point[1], p.Seeds[0].Point[2]))[2]));
  int carina = -1;
  double carinaX = 0.0;
  int bothSides = 0;
  int lowest = seedSlice;
  std::ostringstream profile;
  for (int k = seedSlice; k >= 0; --k)
  {
    std::vector<test::SliceComponent> pieces = test::SliceComponents(mask, g, k);
    pieces.erase(std::remove_if(pieces.begin(), pieces.end(),
                   [](const test::SliceComponent& c) { return c.AreaMm2 < MinimumSection; }),
      pieces.end());
    if (pieces.empty())
    {
      continue;
    }
    lowest = k;
    profile << " z" << g.IndexToPhysical(Eigen::Vector3d(0, 0, k))[2] << ":";
    for (const auto& piece : pieces)
    {
      profile << " " << std::lround(piece.AreaMm2) << "@" << std::lround(piece.Centroid[0]);
    }
    if (carina < 0 && pieces.size() >= 2)
    {
      carina = k;
      carinaX = 0.5 * (pieces[0].Centroid[0] + pieces[1].Centroid[0]);
    }
    if (carina >= 0)
    {
      // LPS: the patient's right is -x, the left +x.
      bool right = false, left = false;
      for (const auto& piece : pieces)
      {
        right = right || piece.Centroid[0] < carinaX - 5.0;
        left = left || piece.Centroid[0] > carinaX + 5.0;
      }
      bothSides += (right && left) ? 1 : 0;
    }
  }
  std::cout << "chest airway sections (mm^2 @ x mm) below the seed:" << profile.str() << std::endl;
  std::vector<long long> leakingPerSlice;
  const long long leaking =
    test::VoxelsMostlyInRange(volume, mask, g, 5.0, -900.0, -400.0, &leakingPerSlice);
  for (int k = 0; k < g.Size[2]; ++k)
  {
    if (leakingPerSlice[k] > 0)
    {
      std::cout << "parenchyma-like voxels at z " << g.IndexToPhysical(Eigen::Vector3d(0, 0, k))[2]
                << ": " << leakingPerSlice[k] << std::endl;
    }
  }
  const double carinaZ = g.IndexToPhysical(Eigen::Vector3d(0, 0, carina))[2];
  std::cout << "chest airway: " << r.Statistics.VolumeMl << " mL, carina at z " << carinaZ
            << " mm, " << bothSides * g.Spacing[2]
            << " mm of slices with both main bronchi, mask to "
            << (seedSlice - lowest) * g.Spacing[2] << " mm below the seed, " << leaking
            << " voxels in parenchyma, " << r.Statistics.SecondsTotal << " s" << std::endl;

  // Measured: 41.3 mL (25.1 mL before the partial-volume step; 40.7 mL with curvature 0.5),
  // carina at z -6.5 mm, 26 mm of slices with both main bronchi, none leaking.
  EXPECT_TRUE(r.Statistics.Converged) << "the front still moves: it may leak with more iterations";
  EXPECT_FALSE(r.Statistics.LeakFound) << "the airway preset's front was taken for a leak";
  ASSERT_GE(carina, 0) << "the airway never splits: no main bronchi";
  EXPECT_GE(bothSides * g.Spacing[2], 16.0) << "both main bronchi below the carina";
  EXPECT_EQ(leaking, 0);
  // Trachea (about 11 cm, 2 cm wide) and main bronchi: a few tens of mL, far below a lung's litres.
  EXPECT_GE(r.Statistics.VolumeMl, 15.0);
  EXPECT_LE(r.Statistics.VolumeMl, 120.0);
  // The trachea runs on into the neck, so the front may reach the volume's top face only.
  const std::array<int, 6>& box = r.Statistics.Roi;
  EXPECT_GT(box[0], 0);
  EXPECT_GT(box[1], 0);
  EXPECT_GT(box[2], 0);
  EXPECT_LT(box[3], g.Size[0] - 1);
  EXPECT_LT(box[4], g.Size[1] - 1);
}

TEST(SegmentationRealData, AbdomenStomachFromSeedsAtTheReferenceMasksDeepestPoints)
{
  LUMEN_REQUIRE_SHARED_DATA("abdomen-ct");
  const auto folder = test::SharedDataDir() / "abdomen-ct";
  auto volume = io::ReadVolume(folder / "example_ct.nii.gz");
  auto reference = io::ReadVolume(folder / "stomach.nii.gz");
  const ImageGeometry g = io::GetGeometry(volume);
  SegmentationParameters p;
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  // Gas, and the gastric contents (fluid and food, +10 .. +60 HU) without the fat around them.
  p.ThresholdLower = -1100.0;
  p.ThresholdUpper = -400.0;
  p.ThresholdBands = { { -10.0, 70.0 } };
  p.ThresholdSmoothness = 10.0;
  // The contents have the intensity of the spleen and the bowel wall that touch the stomach, so
  // the front works in a box 15 mm around the seeds' bubbles, as an ITK-SNAP user draws one.
  p.RoiMargin = 15.0;
  p.RoiGrow = false;
  // A stiffer front (curvature 1.0 instead of 0.2) squeezes less through the narrow contacts.
  p.Curvature = 1.0;
  p.Seeds = test::DeepestSeeds(test::Flags(reference), g, 3, 30.0, 6.0);
  ASSERT_EQ(p.Seeds.size(), 3u);
  for (const Seed& seed : p.Seeds)
  {
    std::cout << "stomach seed " << seed.Point[0] << "," << seed.Point[1] << "," << seed.Point[2]
              << "," << seed.Radius << std::endl;
  }
  const SegmentationResult r = Segment(volume, p);
  const MaskComparison c = CompareMasks(r.Mask, reference);
  std::cout << "abdomen stomach: " << c.ToJson().dump() << " " << r.Statistics.ToJson().dump()
            << std::endl;
  // A known limitation, guarded against regression: this does not meet the aim of 0.80. Measured
  // 0.487, the README's figure (307 mL against the reference's 134 mL; 0.475 with curvature 0.2):
  // inside the box the front still takes in the soft tissue that touches the stomach, which no
  // intensity band separates; a contents band from the bubbles' histogram (median 36 +- 2 x 22 HU)
  // and an edge stop did not help. The bound is the figure less 0.01, so that what is reached is
  // not lost unnoticed.
  EXPECT_GE(c.Dice, 0.477);
  EXPECT_LE(r.Statistics.VolumeMl, 400.0);
  // The deepest seeds lie in the fundus, the body and the antrum: every part is found.
  EXPECT_GE(test::Coverage(r.Mask, test::Flags(reference)), 0.7);
}

TEST(SegmentationRealData, AbdomenStomachWithAnOracleProbabilityMapAsSpeed)
{
  LUMEN_REQUIRE_SHARED_DATA("abdomen-ct");
  const auto folder = test::SharedDataDir() / "abdomen-ct";
  auto volume = io::ReadVolume(folder / "example_ct.nii.gz");
  auto reference = io::ReadVolume(folder / "stomach.nii.gz");
  const ImageGeometry g = io::GetGeometry(volume);
  // An oracle map standing in for a learned model's stomach probability: the reference mask
  // blurred by a 3 mm Gaussian, plus uniform noise of +-0.2, clamped to [0, 1]. It is made from
  // the reference, so the Dice says what Lumen's level set makes of a good map, not what Lumen
  // finds alone. LUMEN_KEEP_ORACLE_MAP=folder keeps a copy for the README's command.
  test::ScratchFolder scratch;
  vtkSmartPointer<vtkImageData> map = test::ProbabilityMap(reference, 3.0, 0.2);
  const auto mapFile = scratch / "stomach-oracle-map.nrrd";
  io::WriteVolume(map, mapFile);
  if (const char* keep = std::getenv("LUMEN_KEEP_ORACLE_MAP"))
  {
    std::filesystem::create_directories(keep);
    io::WriteVolume(map, std::filesystem::path(keep) / "stomach-oracle-map.nrrd");
  }
  // `lumen segment example_ct.nii.gz --seed ... --speed-image map.nrrd`: the default weights
  // (region competition), the same three seeds as the intensity bands' test.
  SegmentationParameters p;
  p.Seeds = test::DeepestSeeds(test::Flags(reference), g, 3, 30.0, 6.0);
  ASSERT_EQ(p.Seeds.size(), 3u);
  std::cout << "lumen segment example_ct.nii.gz";
  for (const Seed& seed : p.Seeds)
  {
    std::cout << " --seed " << seed.Point[0] << "," << seed.Point[1] << "," << seed.Point[2] << ","
              << seed.Radius;
  }
  std::cout << " --speed-image stomach-oracle-map.nrrd --out stomach-mask.nrrd" << std::endl;
  p.SpeedImage = mapFile.string();
  const SegmentationResult r = Segment(volume, p);
  const MaskComparison c = CompareMasks(r.Mask, reference);
  std::cout << "abdomen stomach, oracle probability map as speed: " << c.ToJson().dump() << " "
            << r.Statistics.ToJson().dump() << std::endl;
  // The README's figure (against 0.487 with the computed speed).
  EXPECT_NEAR(c.Dice, OracleMapStomachDice, 0.01);
}

TEST(SegmentationRealData, ChestDefaultAirBandLeaksIntoTheLungsAndTheFrontBeforeItIsKept)
{
  LUMEN_REQUIRE_SHARED_DATA("chest-ct-dicom");
  auto volume = io::ReadVolume(test::SharedDataDir() / "chest-ct-dicom");
  const ImageGeometry g = io::GetGeometry(volume);
  // The default air band (-1200 .. -400 HU) takes in the lung parenchyma: without leak detection
  // the front grows from the trachea into both lungs (131 mL at the iteration limit, growing).
  SegmentationParameters p;
  p.Mode = "threshold";
  p.Seeds = { Seed{ { -13.67, 70.4, 35.5 }, 4.0 } };
  const SegmentationResult r = Segment(volume, p);
  std::cout << "chest, default air band: " << r.Statistics.ToJson().dump() << std::endl;
  ASSERT_TRUE(r.Statistics.LeakFound) << "the leak into the lungs was not seen";
  const auto& leak = *r.Statistics.LeakFound;
  EXPECT_EQ(leak.Rule, "growth");
  EXPECT_LT(leak.Iteration, leak.DetectedIteration);
  EXPECT_LT(leak.VolumeBeforeMl, leak.VolumeAfterMl);
  EXPECT_FALSE(r.Statistics.Converged);
  // The result is the front kept before the leak, far below a lung's litres.
  EXPECT_EQ(r.Statistics.Iterations, leak.Iteration);
  EXPECT_NEAR(r.Statistics.VolumeMl, leak.VolumeBeforeMl, 0.01);
  EXPECT_LE(r.Statistics.VolumeMl, 120.0);
  const std::vector<unsigned char> mask = test::Flags(r.Mask);
  const long long leaking = test::VoxelsMostlyInRange(volume, mask, g, 5.0, -900.0, -400.0);
  std::cout << "chest, default air band: " << r.Statistics.VolumeMl << " mL kept (iteration "
            << leak.Iteration << "), leak seen at iteration " << leak.DetectedIteration << " with "
            << leak.VolumeAfterMl << " mL; " << leaking << " mask voxels in parenchyma"
            << std::endl;

  // on_leak "fail": one line naming the parameter to change.
  test::ExpectLeakIsAnError(volume, p, { "leaked", "threshold_upper" });
}

TEST(SegmentationRealData, ChestDefaultAirBandTextureRuleKeepsTheFrontBeforeTheParenchyma)
{
  LUMEN_REQUIRE_SHARED_DATA("chest-ct-dicom");
  auto volume = io::ReadVolume(test::SharedDataDir() / "chest-ct-dicom");
  const ImageGeometry g = io::GetGeometry(volume);
  // The previous test's run with the texture rule (`--leak-texture 5`): the trachea's air
  // (median -974 HU, spread 15 HU in the seed's bubble) is unlike the parenchyma from 74 HU up.
  SegmentationParameters p;
  p.Mode = "threshold";
  p.LeakTexture = 5.0;
  p.Seeds = { Seed{ { -13.67, 70.4, 35.5 }, 4.0 } };
  const segmentation::detail::LumenIntensity air =
    segmentation::detail::LearnLumen(volume, p.Seeds[0]);
  EXPECT_NEAR(air.Median, -974.0, 2.0);
  EXPECT_NEAR(air.Spread, 14.8, 0.5);
  const SegmentationResult r = Segment(volume, p);
  std::cout << "chest, default air band, texture rule: " << r.Statistics.ToJson().dump()
            << std::endl;
  ASSERT_TRUE(r.Statistics.LeakFound) << "the leak into the lungs was not seen";
  const auto& leak = *r.Statistics.LeakFound;
  const std::vector<unsigned char> mask = test::Flags(r.Mask);
  const long long leaking = test::VoxelsMostlyInRange(volume, mask, g, 5.0, -900.0, -400.0);
  std::cout << "chest, default air band, texture rule: " << r.Statistics.VolumeMl
            << " mL kept (iteration " << leak.Iteration << "), leak seen at iteration "
            << leak.DetectedIteration << " with " << leak.VolumeAfterMl << " mL; " << leaking
            << " mask voxels in parenchyma; texture map "
            << r.Statistics.PhaseSeconds.at("leak_texture") << " s of " << r.Statistics.SecondsTotal
            << " s" << std::endl;
  // Measured (README): seen at iteration 640 (63.4 mL), before the growth rule's 680; the front of
  // iteration 480 kept (54.5 mL), the last that added no voxel of parenchyma texture, where the
  // growth rule keeps the front of 580 (60.4 mL, 129 voxels in parenchyma).
  EXPECT_EQ(leak.Rule, "texture");
  EXPECT_LT(leak.DetectedIteration, 680);
  EXPECT_NEAR(leak.VolumeAfterMl, 63.4, 1.0);
  EXPECT_NEAR(leak.DetectedIteration, 640, 20);
  EXPECT_NEAR(leak.Iteration, 480, 20);
  EXPECT_NEAR(r.Statistics.VolumeMl, 54.5, 1.0);
  EXPECT_EQ(r.Statistics.Iterations, leak.Iteration);
  EXPECT_EQ(leaking, 0);
  // The map costs a pass over the box's voxels and three of running sums per box.
  EXPECT_LT(r.Statistics.PhaseSeconds.at("leak_texture"), 0.1 * r.Statistics.SecondsTotal);

  // The growth rule alone (the previous test): later, and with the front's way into the lung.
  p.LeakTexture = 0.0;
  const SegmentationResult growth = Segment(volume, p);
  ASSERT_TRUE(growth.Statistics.LeakFound);
  const long long growthLeaking =
    test::VoxelsMostlyInRange(volume, test::Flags(growth.Mask), g, 5.0, -900.0, -400.0);
  std::cout << "chest, default air band, growth rule alone: "
            << growth.Statistics.ToJson()["leak"].dump() << ", " << growthLeaking
            << " mask voxels in parenchyma" << std::endl;
  EXPECT_EQ(growth.Statistics.LeakFound->Rule, "growth");
  EXPECT_NEAR(growth.Statistics.LeakFound->DetectedIteration, 680, 20);
  EXPECT_NEAR(growth.Statistics.LeakFound->Iteration, 580, 20);
  EXPECT_NEAR(growth.Statistics.VolumeMl, 60.4, 1.0);
  EXPECT_NEAR(growthLeaking, 129, 20);

  // on_leak "fail": one line naming the texture rule's parameter too.
  p.LeakTexture = 5.0;
  test::ExpectLeakIsAnError(volume, p, { "leak_texture" });
}
