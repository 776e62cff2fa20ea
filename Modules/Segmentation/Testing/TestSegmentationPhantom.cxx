// Segmentation on the synthetic phantom against its exact truth mask (issue targets; heavy).
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>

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
  EXPECT_GE(c.Dice, 0.95);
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
  EXPECT_GE(c.Dice, 0.93);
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
  EXPECT_GE(c.Dice, 0.95);
}
