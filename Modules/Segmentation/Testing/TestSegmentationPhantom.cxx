// Segmentation on the synthetic phantom against its exact truth mask (issue targets), the
// stopping rule on a ball with a long thin tube, and the leak watch's texture rule on the airway
// phantom and the upper-GI ones (heavy).
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <memory>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
const phantom::Phantom& SmallPhantom(const std::string& modality = "ct", bool fluid = false)
{
  static std::map<std::string, phantom::Phantom> cache;
  const std::string key = modality + (fluid ? "-fluid" : "");
  auto found = cache.find(key);
  if (found == cache.end())
  {
    phantom::PhantomParameters p;
    p.Size = "small";
    p.Modality = modality;
    p.FluidLevel = fluid;
    found = cache.emplace(key, phantom::Generate(p)).first;
  }
  return found->second;
}

SegmentationParameters PhantomParameters(const phantom::Phantom& ph)
{
  SegmentationParameters p;
  p.Seeds = SegmentationParameters::SeedsFromJson(ph.Seeds, "seeds.json");
  return p;
}

} // namespace

TEST(Segmentation, SmallPhantomEdgeReportPresetDice)
{
  const phantom::Phantom& ph = SmallPhantom();
  SegmentationParameters p = PhantomParameters(ph);
  const SegmentationResult r = Segment(ph.Volume, p);
  const MaskComparison c = CompareMasks(r.Mask, ph.Mask);
  std::cout << "small CT edge/report: " << c.ToJson().dump() << " " << r.Statistics.ToJson().dump()
            << std::endl;
  // README: Dice 0.989 (measured 0.9892); the bound is the claim less 0.01.
  EXPECT_GE(c.Dice, 0.979);
  EXPECT_EQ(io::GetGeometry(r.Mask).Size, io::GetGeometry(ph.Volume).Size);
  EXPECT_NEAR(r.Statistics.VolumeMl, c.VolumeMl, 1e-9);
}

TEST(Segmentation, SmallPhantomThresholdDice)
{
  const phantom::Phantom& ph = SmallPhantom();
  SegmentationParameters p = PhantomParameters(ph);
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  const SegmentationResult r = Segment(ph.Volume, p);
  const MaskComparison c = CompareMasks(r.Mask, ph.Mask);
  std::cout << "small CT threshold: " << c.ToJson().dump() << " " << r.Statistics.ToJson().dump()
            << std::endl;
  EXPECT_GE(c.Dice, 0.95);
}

TEST(Segmentation, SmallRgbPhantomClusterDice)
{
  const phantom::Phantom& ph = SmallPhantom("rgb");
  SegmentationParameters p = PhantomParameters(ph);
  p.Mode = "cluster";
  p.ApplyPreset("itksnap-region");
  const SegmentationResult r = Segment(ph.Volume, p);
  const MaskComparison c = CompareMasks(r.Mask, ph.Mask);
  std::cout << "small RGB cluster: " << c.ToJson().dump() << " " << r.Statistics.ToJson().dump()
            << std::endl;
  // README: Dice 0.969 (measured 0.9691); the bound is the claim less 0.01.
  EXPECT_GE(c.Dice, 0.959);
}

TEST(Segmentation, MediumPhantomEdgeReportPresetDice)
{
  phantom::PhantomParameters pp;
  pp.Size = "medium";
  const phantom::Phantom ph = phantom::Generate(pp);
  SegmentationParameters p = PhantomParameters(ph);
  const SegmentationResult r = Segment(ph.Volume, p);
  const MaskComparison c = CompareMasks(r.Mask, ph.Mask);
  std::cout << "medium CT edge/report: " << c.ToJson().dump() << " " << r.Statistics.ToJson().dump()
            << std::endl;
  // README: Dice 0.993 after 30 iterations from the flooded front (measured 0.9930); the bound is
  // the claim less 0.01.
  EXPECT_GE(c.Dice, 0.983);
  EXPECT_TRUE(r.Statistics.Converged);
  EXPECT_FALSE(r.Statistics.TouchesVolumeBorder);
}

TEST(Segmentation, MediumPhantomEvolvedOnA1Point5MillimetreGridDice)
{
  phantom::PhantomParameters pp;
  pp.Size = "medium";
  const phantom::Phantom ph = phantom::Generate(pp);
  SegmentationParameters p = PhantomParameters(ph);
  p.ResampleMm = 1.5;
  const SegmentationResult r = Segment(ph.Volume, p);
  const MaskComparison c = CompareMasks(r.Mask, ph.Mask);
  std::cout << "medium CT edge/report on 1.5 mm: " << c.ToJson().dump() << " "
            << r.Statistics.ToJson().dump() << std::endl;
  // README (benchmark table, `resample_mm` 1.5, the result on the input's grid): Dice 0.989; the
  // bound is the claim less 0.01.
  EXPECT_GE(c.Dice, 0.979);
  EXPECT_EQ(io::GetGeometry(r.Mask).Size, io::GetGeometry(ph.Volume).Size);
}

// A ball of gas (radius 25 mm) with a tube (radius 2 mm, 100 mm long) out of it, in tissue. From a
// bubble in the ball, with threshold speed (no flooded start), the tube's front adds about 30
// voxels per 20 iterations, a quarter of what a rule on the volume alone (0.2 %) lets stop; the
// rule must let it run to the tube's end.
TEST(Segmentation, FrontRunningAlongAThinTubeIsNotStopped)
{
  const int nx = 64, ny = 64, nz = 170;
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(nx, ny, nz);
  volume->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(volume->GetScalarPointer());
  const double cx = 32.0, cy = 32.0, cz = 35.0;
  const int tubeEnd = 160;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        const double dx = i - cx, dy = j - cy, dz = k - cz;
        const bool ball = dx * dx + dy * dy + dz * dz <= 25.0 * 25.0;
        const bool tube = k >= cz && k <= tubeEnd && dx * dx + dy * dy <= 2.0 * 2.0;
        *v++ = static_cast<short>(ball || tube ? -1000 : 40);
      }
  SegmentationParameters p;
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  p.Iterations = 4000;
  p.RoiMargin = 200.0; // the whole volume: this is about the stopping rule, not the box
  p.Seeds = { Seed{ { cx, cy, cz }, 20.0 } };
  const SegmentationResult r = Segment(volume, p);
  const auto* mask = static_cast<const unsigned char*>(r.Mask->GetScalarPointer());
  int reached = 0;
  for (int k = 0; k < nz; ++k)
  {
    reached = mask[32 + nx * (32 + static_cast<size_t>(ny) * k)] ? k : reached;
  }
  std::cout << "thin tube: front reached k = " << reached << " of " << tubeEnd << " "
            << r.Statistics.ToJson().dump() << std::endl;
  EXPECT_GE(reached, tubeEnd - 2);
  EXPECT_TRUE(r.Statistics.Converged);
}

namespace
{
/// Mask voxels farther than one voxel (26-neighbourhood) from the truth's lumen.
long long OutsideTheTruth(vtkImageData* mask, vtkImageData* truth)
{
  const ImageGeometry g = io::GetGeometry(truth);
  const auto* m = static_cast<const unsigned char*>(mask->GetScalarPointer());
  const auto* t = static_cast<const unsigned char*>(truth->GetScalarPointer());
  long long outside = 0;
  for (int k = 0; k < g.Size[2]; ++k)
    for (int j = 0; j < g.Size[1]; ++j)
      for (int i = 0; i < g.Size[0]; ++i)
      {
        if (!m[i + static_cast<size_t>(g.Size[0]) * (j + static_cast<size_t>(g.Size[1]) * k)])
        {
          continue;
        }
        bool near = false;
        for (int dk = -1; dk <= 1 && !near; ++dk)
          for (int dj = -1; dj <= 1 && !near; ++dj)
            for (int di = -1; di <= 1 && !near; ++di)
            {
              const int x = i + di, y = j + dj, z = k + dk;
              near = x >= 0 && y >= 0 && z >= 0 && x < g.Size[0] && y < g.Size[1] &&
                z < g.Size[2] &&
                t[x + static_cast<size_t>(g.Size[0]) * (y + static_cast<size_t>(g.Size[1]) * z)];
            }
        outside += near ? 0 : 1;
      }
  return outside;
}
} // namespace

// The airway phantom (small, 1 mm voxels) with the airway preset but the band set too wide (the
// default gas band's -400 HU for the preset's -930, `lumen segment --organ airway --upper -400`):
// its parenchyma (-890 .. -810 HU and a noise of 20 HU) is inside the band, and the walls of its
// thinner branches are thinner than a voxel, so the front leaks out of them at once.
TEST(SegmentationLeakTexture, AirwayPhantomWithTheBandSetTooWideLeaksIntoItsParenchymaAndIsCaught)
{
  phantom::PhantomParameters pp;
  pp.Organ = "airway";
  const phantom::Phantom ph = phantom::Generate(pp);
  SegmentationParameters p = PhantomParameters(ph);
  p.ApplyOrgan("airway");
  p.ThresholdUpper = -400.0;
  // Without the texture rule the preset's bound (150 mL) is what sees the leak.
  p.LeakTexture = 0.0;
  const SegmentationResult bound = Segment(ph.Volume, p);
  ASSERT_TRUE(bound.Statistics.LeakFound) << bound.Statistics.ToJson().dump();
  EXPECT_EQ(bound.Statistics.LeakFound->Rule, "maximum_volume");
  p.LeakTexture = 5.0; // the preset's
  const SegmentationResult r = Segment(ph.Volume, p);
  const long long outside = OutsideTheTruth(r.Mask, ph.Mask);
  std::cout << "airway phantom, --upper -400: bound " << bound.Statistics.ToJson()["leak"].dump()
            << ", " << OutsideTheTruth(bound.Mask, ph.Mask)
            << " mask voxels off the lumen; texture rule " << r.Statistics.ToJson()["leak"].dump()
            << ", " << outside << "; truth " << ph.AnalyticLumenVolumeMl << " mL" << std::endl;
  ASSERT_TRUE(r.Statistics.LeakFound) << r.Statistics.ToJson().dump();
  const auto& leak = *r.Statistics.LeakFound;
  EXPECT_EQ(leak.Rule, "texture");
  // Measured: seen at iteration 40 (18.1 mL), the front of iteration 10 kept (2.70 mL: the
  // leak begins with the first iterations), where the bound sees it at 120 and keeps 142 mL,
  // twice the tree's 75.9 mL.
  EXPECT_LT(leak.DetectedIteration, bound.Statistics.LeakFound->DetectedIteration);
  EXPECT_NEAR(leak.DetectedIteration, 40, 10);
  EXPECT_EQ(leak.Iteration, 10);
  EXPECT_NEAR(bound.Statistics.LeakFound->DetectedIteration, 120, 10);
  EXPECT_NEAR(bound.Statistics.LeakFound->VolumeBeforeMl, 142.1, 2.0);
  EXPECT_NEAR(leak.VolumeBeforeMl, 2.70, 0.1);
  EXPECT_EQ(outside, 0);
  EXPECT_GT(OutsideTheTruth(bound.Mask, ph.Mask), 10000);
}

// Where the lumen is all there is in the band, the texture rule sees nothing and changes nothing:
// the small upper-GI phantom with threshold speed (gas against soft tissue) and the RGB one with
// cluster speed.
TEST(SegmentationLeakTexture, PhantomsWithoutALeakAreUnchanged)
{
  for (const std::string mode : { "threshold", "cluster" })
  {
    const phantom::Phantom& ph = SmallPhantom(mode == "cluster" ? "rgb" : "ct");
    SegmentationParameters p = PhantomParameters(ph);
    p.Mode = mode;
    p.ApplyPreset("itksnap-region");
    const SegmentationResult plain = Segment(ph.Volume, p);
    p.LeakTexture = 5.0;
    const SegmentationResult r = Segment(ph.Volume, p);
    EXPECT_FALSE(r.Statistics.LeakFound) << mode << ": " << r.Statistics.ToJson().dump();
    EXPECT_GT(r.Statistics.PhaseSeconds.count("leak_texture"), 0u) << mode;
    EXPECT_EQ(r.Statistics.Iterations, plain.Statistics.Iterations) << mode;
    const auto* a = static_cast<const float*>(r.LevelSet->GetScalarPointer());
    const auto* b = static_cast<const float*>(plain.LevelSet->GetScalarPointer());
    EXPECT_TRUE(std::equal(a, a + r.LevelSet->GetNumberOfPoints(), b)) << mode;
  }
}
