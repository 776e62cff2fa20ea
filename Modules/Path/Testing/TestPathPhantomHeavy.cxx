// The README's figures on the medium phantom (the surface of its truth mask, adaptive planes
// every 5 mm): mean 0.29 mm, max 1.67 mm from the truth centreline, 100 % inside, 100 % of its
// length, held within a quarter of the distances (the planes just below the gastroesophageal
// junction take in part of the fundus; their centroids, off the lumen's line, are left out).
// Inside is judged twice: by LumenClearance on the surface (what the spline refinement enforces)
// and by the phantom's exact analytic lumen. At 2 mm planes the march must not drift (mean and
// coverage held, not the maximum).
#include "lumenPhantomPath.h"
#include "lumenTestSupport.h"

TEST(PathPhantomHeavy, MediumAdaptivePathMeetsTheTarget)
{
  const auto p = lumen::test::MakePhantomSurface("medium");
  const auto e = lumen::test::MeasurePhantomPath(p, "adaptive", 5.0);
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_EQ(e.AnalyticInsideFraction, 1.0);
  EXPECT_LE(e.MeanDistance, 0.29 * 1.25);
  EXPECT_LE(e.MaxDistance, 1.67 * 1.25);
  EXPECT_GE(e.Coverage, 0.99);
  const auto fine = lumen::test::MeasurePhantomPath(p, "adaptive", 2.0);
  EXPECT_GE(fine.InsideFraction, 0.99);
  EXPECT_GE(fine.AnalyticInsideFraction, 0.99);
  EXPECT_LE(fine.MeanDistance, 1.0);
  EXPECT_GE(fine.Coverage, 0.95);
  // The report's axis planes leave the lumen in the stomach (README: the centroids 89 % inside,
  // the spline through them 77 %), by either judge of inside.
  const auto axis = lumen::test::MeasurePhantomPath(p, "axis", 5.0, true);
  EXPECT_LT(axis.InsideFraction, 0.9);
  EXPECT_LT(axis.AnalyticInsideFraction, 0.9);
  EXPECT_GT(axis.MeanDistance, 5.0);
  const auto axisPath = lumen::test::MeasurePhantomPath(p, "axis", 5.0);
  EXPECT_LT(axisPath.InsideFraction, 0.9);
  EXPECT_LT(axisPath.AnalyticInsideFraction, 0.9);
  EXPECT_GT(axisPath.MeanDistance, 5.0);
}
