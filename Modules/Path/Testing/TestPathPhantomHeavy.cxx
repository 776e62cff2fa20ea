// The phantom target on the medium phantom (the surface of its truth mask): mean
// distance to the truth centreline <= 1.0 mm, every sample inside, >= 95 % of the truth's length
// covered, maximum <= 4 mm (the planes just below the gastroesophageal junction take in part of the
// fundus; their centroids, off the lumen's line, are left out). At 2 mm planes the march must not
// drift (mean and coverage held, not the maximum).
#include "lumenPhantomPath.h"
#include "lumenTestSupport.h"

TEST(PathPhantomHeavy, MediumAdaptivePathMeetsTheTarget)
{
  const auto p = lumen::test::MakePhantomSurface("medium");
  const auto e = lumen::test::MeasurePhantomPath(p, "adaptive", 5.0);
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_LE(e.MeanDistance, 1.0);
  EXPECT_LE(e.MaxDistance, 4.0);
  EXPECT_GE(e.Coverage, 0.95);
  const auto fine = lumen::test::MeasurePhantomPath(p, "adaptive", 2.0);
  EXPECT_GE(fine.InsideFraction, 0.99);
  EXPECT_LE(fine.MeanDistance, 1.0);
  EXPECT_GE(fine.Coverage, 0.95);
  const auto axis = lumen::test::MeasurePhantomPath(p, "axis", 5.0, true);
  EXPECT_LT(axis.InsideFraction, 0.9);
}
