// The walk-through on the small phantom (the surface of its truth mask): the adaptive path from
// the esophagus to the duodenum stays inside and follows the truth centreline; the report's axis
// planes leave the lumen in the stomach, where one plane cuts it two or three times.
#include "lumenPhantomPath.h"
#include "lumenTestSupport.h"

#include <iostream>

namespace
{
const lumen::test::PhantomSurface& Small()
{
  static const lumen::test::PhantomSurface p = lumen::test::MakePhantomSurface("small");
  return p;
}
} // namespace

TEST(PathPhantom, SmallAdaptivePathStaysInsideAndFollowsTheTruth)
{
  const auto e = lumen::test::MeasurePhantomPath(Small(), "adaptive", 5.0);
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_LT(e.MeanDistance, 1.0);
  EXPECT_LE(e.MaxDistance, 4.0);
  EXPECT_GT(e.Coverage, 0.95);
}

TEST(PathPhantom, SmallAdaptivePathAtTwoMillimetrePlanesDoesNotDrift)
{
  // Planes near the triangle size: the march once drifted out in the funnel into the pylorus,
  // where a plane tilted by the lagging direction grazed the wall.
  const auto e = lumen::test::MeasurePhantomPath(Small(), "adaptive", 2.0);
  EXPECT_EQ(e.InsideFraction, 1.0);
  EXPECT_LT(e.MeanDistance, 1.0);
  EXPECT_LE(e.MaxDistance, 4.0);
  EXPECT_GT(e.Coverage, 0.95);
}

TEST(PathPhantom, SmallAxisPlanesLeaveTheLumenInTheStomach)
{
  const auto e = lumen::test::MeasurePhantomPath(Small(), "axis", 5.0, true);
  EXPECT_LT(e.InsideFraction, 0.9);
  EXPECT_GT(e.MeanDistance, 5.0);
  // The spline through them, refined as far as it helps, is the report's path: written (with
  // AllowOutside) and outside in the stomach too.
  const auto path = lumen::test::MeasurePhantomPath(Small(), "axis", 5.0);
  EXPECT_GT(path.Samples, 400);
  EXPECT_LT(path.InsideFraction, 0.9);
  EXPECT_GT(path.MeanDistance, 5.0);
}
