// The joining of the pieces the seeds lie in (lumenSegmentationJoin.cxx) on a small CT made here:
// two gas-filled stretches of lumen joined by a channel two voxels thick whose partial-volume
// voxels (-600 HU) lie above the colon preset's band (-700 HU), as in a collapsed stretch.
#include "lumenGeometry.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
namespace seg = lumen::segmentation;

/// 40 x 24 x 24 voxels of 1 mm: soft tissue (+40 HU), gas (-1000 HU) in two cylinders of radius
/// 6 mm along x (x 2..15 and 25..36), and between them a channel of 2 x 2 voxels at -600 HU.
vtkSmartPointer<vtkImageData> CollapsedLumen()
{
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(40, 24, 24);
  volume->SetSpacing(1.0, 1.0, 1.0);
  volume->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(volume->GetScalarPointer());
  for (int k = 0; k < 24; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 40; ++i)
      {
        const double r = std::hypot(j - 11.5, k - 11.5);
        const bool gas = r <= 6.0 && ((i >= 2 && i <= 15) || (i >= 25 && i <= 36));
        const bool channel = i > 15 && i < 25 && (j == 11 || j == 12) && (k == 11 || k == 12);
        v[i + 40 * (j + 24 * k)] = static_cast<short>(gas ? -1000 : channel ? -600 : 40);
      }
  return volume;
}

seg::SegmentationParameters ColonParameters(double joinGap)
{
  seg::SegmentationParameters p;
  p.ApplyOrgan("colon");
  p.JoinGapMm = joinGap;
  p.Seeds = { { { 8.0, 11.5, 11.5 }, 3.0 }, { { 31.0, 11.5, 11.5 }, 3.0 } };
  return p;
}

bool Inside(const seg::SegmentationResult& result, int i, int j, int k)
{
  return static_cast<const unsigned char*>(result.Mask->GetScalarPointer(i, j, k))[0] != 0;
}
} // namespace

TEST(SegmentationJoin, SeedsInPiecesApartAreJoinedAcrossTheNarrowChannel)
{
  const auto volume = CollapsedLumen();
  // Without joining, the front stops at both ends of the channel.
  const seg::SegmentationResult apart = seg::Segment(volume, ColonParameters(0.0));
  EXPECT_TRUE(apart.Statistics.Joins.empty());
  EXPECT_FALSE(Inside(apart, 20, 11, 11));
  EXPECT_TRUE(Inside(apart, 8, 11, 11));
  EXPECT_TRUE(Inside(apart, 31, 11, 11));

  // The colon preset joins them: the channel's middle is inside, the tissue beside it is not.
  const seg::SegmentationResult joined = seg::Segment(volume, ColonParameters(20.0));
  ASSERT_EQ(joined.Statistics.Joins.size(), 1u) << joined.Statistics.ToJson().dump();
  const auto& join = joined.Statistics.Joins.front();
  EXPECT_TRUE(Inside(joined, 20, 11, 11));
  EXPECT_TRUE(Inside(joined, 20, 12, 12));
  EXPECT_FALSE(Inside(joined, 20, 11, 15));
  EXPECT_FALSE(Inside(joined, 20, 15, 11));
  // The gap runs between the pieces' ends (x 15 .. 25, less what the front took of the channel).
  EXPECT_GT(join.GapMm, 2.0);
  EXPECT_LT(join.GapMm, 11.0);
  EXPECT_NEAR(join.Point[0], 20.0, 3.0);
  // It adds the channel (36 voxels of 1 mm³) and, in its box, the gas at the wall that the
  // preset's pre-smoothing (1 mm) left outside: not the tissue around them.
  EXPECT_GT(join.VolumeMl, 0.036);
  EXPECT_LT(join.VolumeMl, 1.0);
  EXPECT_NEAR(joined.Statistics.VolumeMl, apart.Statistics.VolumeMl + join.VolumeMl, 1e-9);
  const lumen::Json json = joined.Statistics.ToJson();
  ASSERT_EQ(json["joins"].size(), 1u);
  EXPECT_NEAR(json["joins"][0]["gap_mm"].get<double>(), join.GapMm, 1e-12);
}

TEST(SegmentationJoin, GapWiderThanTheLimitIsLeftAloneAndTheLimitReadsBack)
{
  const auto volume = CollapsedLumen();
  // A limit below the gap: the pieces stay apart (with a warning).
  const seg::SegmentationResult narrow = seg::Segment(volume, ColonParameters(1.0));
  EXPECT_TRUE(narrow.Statistics.Joins.empty());
  EXPECT_FALSE(Inside(narrow, 20, 11, 11));
  // The join_gap_mm key reads back, and a value out of range names it.
  seg::SegmentationParameters p = ColonParameters(12.5);
  EXPECT_DOUBLE_EQ(seg::SegmentationParameters::FromJson(p.ToJson(), "test").JoinGapMm, 12.5);
  p.JoinGapMm = 101.0;
  try
  {
    p.Validate();
    FAIL() << "join_gap_mm 101 was accepted";
  }
  catch (const lumen::ParameterError& error)
  {
    EXPECT_NE(std::string(error.what()).find("join_gap_mm"), std::string::npos) << error.what();
  }
}
