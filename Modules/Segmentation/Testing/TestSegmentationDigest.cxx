// Segment()'s exact output on the small CT phantom, as a digest of the mask's and the level set's
// bytes and of the statistics that do not depend on time. The constants were recorded from the
// code as it is; a change of the result (not only of its quality) makes these tests fail, so a
// restructuring of Segment() can prove it kept the output bit for bit.
#include "lumenDigest.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <string>

using namespace lumen;
using namespace lumen::segmentation;
using lumen::test::Fnv1a;
using lumen::test::Hex;

namespace
{
/// Digests of the mask, the level set and the time-independent statistics.
struct Digest
{
  std::uint64_t Mask = 0;
  std::uint64_t LevelSet = 0;
  std::uint64_t Statistics = 0;
};

Digest DigestOf(const SegmentationResult& r)
{
  Digest d;
  Fnv1a mask;
  lumen::test::AddImage(mask, r.Mask);
  d.Mask = mask.Get();
  Fnv1a levelSet;
  lumen::test::AddImage(levelSet, r.LevelSet);
  d.LevelSet = levelSet.Get();
  const SegmentationStatistics& s = r.Statistics;
  Fnv1a stats;
  stats.AddValue(s.Voxels);
  stats.AddValue(s.VolumeMl);
  stats.AddValue(s.Iterations);
  stats.AddValue(s.RmsChange);
  stats.AddValue(s.Converged);
  stats.AddValue(s.Roi);
  stats.AddValue(s.RoiGrowths);
  stats.AddValue(s.TouchesVolumeBorder);
  d.Statistics = stats.Get();
  std::cout << "digest: mask " << Hex(d.Mask) << " level set " << Hex(d.LevelSet) << " statistics "
            << Hex(d.Statistics) << " (" << s.Voxels << " voxels, " << s.Iterations
            << " iterations, " << s.RoiGrowths << " growths)" << std::endl;
  return d;
}

phantom::Phantom SmallPhantom(const std::string& modality)
{
  phantom::PhantomParameters p;
  p.Size = "small";
  p.Modality = modality;
  return phantom::Generate(p);
}

const phantom::Phantom& SmallCtPhantom()
{
  static const phantom::Phantom ph = SmallPhantom("ct");
  return ph;
}

SegmentationParameters PhantomParameters(const phantom::Phantom& ph = SmallCtPhantom())
{
  SegmentationParameters p;
  p.Seeds = SegmentationParameters::SeedsFromJson(ph.Seeds, "seeds.json");
  return p;
}

void ExpectDigest(const SegmentationParameters& p, const Digest& expected,
  const phantom::Phantom& ph = SmallCtPhantom())
{
  const SegmentationResult r = Segment(ph.Volume, p);
  const Digest d = DigestOf(r);
  EXPECT_EQ(Hex(d.Mask), Hex(expected.Mask));
  EXPECT_EQ(Hex(d.LevelSet), Hex(expected.LevelSet));
  EXPECT_EQ(Hex(d.Statistics), Hex(expected.Statistics));
}
} // namespace

TEST(SegmentationDigest, SmallPhantomEdgeFloodedFront)
{
  ExpectDigest(
    PhantomParameters(), { 0xed3c9b8aa935a420ULL, 0x4f23ceb0d2254b95ULL, 0x240298afef6e41bfULL });
}

TEST(SegmentationDigest, SmallPhantomEdgeFloodInAGrowingBox)
{
  // A margin of 2 mm: the flood runs out of the seeds' box, which is guessed and grown.
  SegmentationParameters p = PhantomParameters();
  p.RoiMargin = 2.0;
  ExpectDigest(p, { 0xed3c9b8aa935a420ULL, 0x4f23ceb0d2254b95ULL, 0x1753b585721ed75cULL });
}

TEST(SegmentationDigest, SmallPhantomThreshold)
{
  SegmentationParameters p = PhantomParameters();
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  // Far from converged, but the same iterations give the same front (and keep the test short).
  p.Iterations = 60;
  ExpectDigest(p, { 0x2678bfc815b74cfaULL, 0x0127c9136bdb8baeULL, 0x0511bc1f33a98a85ULL });
}

TEST(SegmentationDigest, SmallPhantomThresholdInAGrowingBox)
{
  // A margin of 2 mm: the front soon reaches the box's sides and the box grows.
  SegmentationParameters p = PhantomParameters();
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  p.RoiMargin = 2.0;
  p.Iterations = 60;
  ExpectDigest(p, { 0x2678bfc815b74cfaULL, 0xcb0311b37205d2e3ULL, 0x2ae9a0190f2cf4bdULL });
}

TEST(SegmentationDigest, SmallRgbPhantomCluster)
{
  const phantom::Phantom ph = SmallPhantom("rgb");
  SegmentationParameters p = PhantomParameters(ph);
  p.Mode = "cluster";
  p.ApplyPreset("itksnap-region");
  p.Iterations = 60;
  ExpectDigest(p, { 0x6f786e4e973f988dULL, 0x44dfd28046cc01acULL, 0xa58d6e76332d52eeULL }, ph);
}
