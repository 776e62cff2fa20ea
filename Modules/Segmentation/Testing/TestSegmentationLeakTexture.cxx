// The leak watch's texture rule (lumenLeakTexture.h) on a small synthetic CT: a smooth tube of air
// through textured lung-like tissue, behind a wall with or without a thin breach; its parameter.
#include "lumenError.h"
#include "lumenSegmentation.h"
#include "lumenSegmentationTestHelpers.h"

#include <vtkImageData.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
/// A reproducible standard normal value for voxel `i` (a hash, then Box-Muller).
double Noise(std::uint64_t i)
{
  auto hash = [](std::uint64_t x)
  {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  };
  const double u1 = (static_cast<double>(hash(2 * i) >> 11) + 0.5) / 9007199254740992.0;
  const double u2 = (static_cast<double>(hash(2 * i + 1) >> 11) + 0.5) / 9007199254740992.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

constexpr int Nx = 100, Ny = 48, Nz = 48;

/// A CT of 1 mm voxels: textured lung-like tissue (-850 HU, noise of 40 HU) around an air tube
/// along x (radius 5 mm, x 4 .. 95, -1000 HU with a noise of 10 HU) inside a wall of soft tissue
/// (+40 HU, 2 mm, closed at both ends). With `breach`, a hole of 2 mm radius through the wall at x
/// 48 .. 51 on the +y side joins the tube to the tissue.
vtkSmartPointer<vtkImageData> TubeInTexturedTissue(bool breach)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(Nx, Ny, Nz);
  image->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(image->GetScalarPointer());
  std::uint64_t voxel = 0;
  for (int k = 0; k < Nz; ++k)
    for (int j = 0; j < Ny; ++j)
      for (int i = 0; i < Nx; ++i, ++voxel)
      {
        const double r = std::hypot(j - 24.0, k - 24.0);
        const bool tube = i >= 4 && i <= 95;
        const bool hole = breach && i >= 48 && i <= 51 && j > 24 && std::abs(k - 24.0) <= 2.0;
        double value = -850.0 + 40.0 * Noise(voxel);
        if (tube && (r <= 5.0 || (hole && r <= 7.0)))
        {
          value = -1000.0 + 10.0 * Noise(voxel);
        }
        else if (i >= 2 && i <= 97 && r <= 7.0)
        {
          value = 40.0 + 10.0 * Noise(voxel);
        }
        *v++ = static_cast<short>(std::lround(value));
      }
  return image;
}

SegmentationParameters TubeSeed()
{
  SegmentationParameters p; // the default air band, -1200 .. -400 HU: it takes in the tissue
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  p.Seeds = { Seed{ { 10.0, 24.0, 24.0 }, 2.5 } };
  p.Iterations = 1500;
  return p;
}

/// Mask voxels outside the tube's lumen (radius 5 mm and a voxel of partial volume).
long long OutsideTheTube(const SegmentationResult& r)
{
  const auto* m = static_cast<const unsigned char*>(r.Mask->GetScalarPointer());
  long long outside = 0;
  for (int k = 0; k < Nz; ++k)
    for (int j = 0; j < Ny; ++j)
      for (int i = 0; i < Nx; ++i)
      {
        outside += *m++ && std::hypot(j - 24.0, k - 24.0) > 6.0 ? 1 : 0;
      }
  return outside;
}
} // namespace

TEST(SegmentationLeakTexture, BreachIntoTexturedTissueIsCaughtBeforeTheGrowthRule)
{
  const auto volume = TubeInTexturedTissue(true);
  SegmentationParameters p = TubeSeed();
  // The growth rule alone: it sees the front through the breach once the shell it adds in the
  // tissue grows fast enough.
  const SegmentationResult growth = Segment(volume, p);
  ASSERT_TRUE(growth.Statistics.LeakFound) << growth.Statistics.ToJson().dump();
  EXPECT_EQ(growth.Statistics.LeakFound->Rule, "growth");
  p.LeakTexture = 5.0;
  const SegmentationResult r = Segment(volume, p);
  std::cout << "breach, growth rule: " << growth.Statistics.ToJson()["leak"].dump() << ", "
            << OutsideTheTube(growth)
            << " voxels outside the tube; texture rule: " << r.Statistics.ToJson()["leak"].dump()
            << ", " << OutsideTheTube(r) << std::endl;
  ASSERT_TRUE(r.Statistics.LeakFound) << r.Statistics.ToJson().dump();
  const auto& leak = *r.Statistics.LeakFound;
  EXPECT_EQ(leak.Rule, "texture");
  EXPECT_LT(leak.DetectedIteration, growth.Statistics.LeakFound->DetectedIteration);
  EXPECT_EQ(r.Statistics.Iterations, leak.Iteration);
  EXPECT_NEAR(r.Statistics.VolumeMl, leak.VolumeBeforeMl, 1e-9);
  // Measured: seen at iteration 300, the front of iteration 250 kept (3.84 mL), where the growth
  // rule sees it at 310 and keeps the front of 210 (3.31 mL). The kept front is the tube up to
  // and a little past the breach, none of the tissue, less than the tube's pi 5^2 92 = 7.2 mL.
  EXPECT_EQ(OutsideTheTube(r), 0);
  EXPECT_GE(r.Statistics.VolumeMl, growth.Statistics.VolumeMl);
  EXPECT_LE(r.Statistics.VolumeMl, 7.3);

  // on_leak "fail": one line naming the texture rule's parameter.
  test::ExpectLeakIsAnError(volume, p, { "leak_texture" });
}

TEST(SegmentationLeakTexture, SmoothTubeInTexturedTissueIsNoLeakAndTheRuleChangesNothing)
{
  const auto volume = TubeInTexturedTissue(false);
  SegmentationParameters p = TubeSeed();
  p.LeakTexture = 5.0;
  const SegmentationResult r = Segment(volume, p);
  EXPECT_FALSE(r.Statistics.LeakFound) << r.Statistics.ToJson().dump();
  EXPECT_EQ(OutsideTheTube(r), 0);
  EXPECT_GT(r.Statistics.PhaseSeconds.count("leak_texture"), 0u);
  p.LeakTexture = 0.0;
  const SegmentationResult unchecked = Segment(volume, p);
  EXPECT_EQ(unchecked.Statistics.PhaseSeconds.count("leak_texture"), 0u);
  EXPECT_EQ(unchecked.Statistics.Iterations, r.Statistics.Iterations);
  const auto* a = static_cast<const float*>(r.LevelSet->GetScalarPointer());
  const auto* b = static_cast<const float*>(unchecked.LevelSet->GetScalarPointer());
  EXPECT_TRUE(std::equal(a, a + r.LevelSet->GetNumberOfPoints(), b)) << "the level sets differ";
}

TEST(SegmentationLeakTexture, ParameterIsZeroOrOneToAHundredAndRoundTrips)
{
  SegmentationParameters p;
  p.Seeds = { Seed{ { 1.0, 2.0, 3.0 }, 4.0 } };
  EXPECT_DOUBLE_EQ(p.LeakTexture, 0.0);
  EXPECT_NO_THROW(p.Validate());
  for (const double bad : { 0.5, -1.0, 101.0, std::nan("") })
  {
    p.LeakTexture = bad;
    try
    {
      p.Validate();
      ADD_FAILURE() << bad << " was accepted";
    }
    catch (const ParameterError& e)
    {
      EXPECT_NE(std::string(e.what()).find("leak_texture"), std::string::npos) << e.what();
    }
  }
  p.LeakTexture = 7.5;
  EXPECT_NO_THROW(p.Validate());
  EXPECT_DOUBLE_EQ(SegmentationParameters::FromJson(p.ToJson(), "t").LeakTexture, 7.5);
  // The organs whose band takes in the lung next to them turn it on.
  for (const char* organ : { "airway", "esophagus" })
  {
    SegmentationParameters q;
    q.ApplyOrgan(organ);
    EXPECT_DOUBLE_EQ(q.LeakTexture, 5.0) << organ;
  }
  SegmentationParameters colon;
  colon.ApplyOrgan("colon");
  EXPECT_DOUBLE_EQ(colon.LeakTexture, 0.0);
}
