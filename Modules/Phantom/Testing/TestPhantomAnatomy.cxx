// The analytic anatomy alone: a smooth centreline that never lets the tube touch itself, and radii
// in the anatomical ranges.
#include "lumenPhantomAnatomy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using lumen::phantom::Anatomy;

TEST(PhantomAnatomy, CentrelineIsContinuousWithContinuousTangent)
{
  const Anatomy& a = Anatomy::Get();
  ASSERT_GT(a.GetPieces().size(), 10u);
  for (const auto& piece : a.GetPieces())
  {
    if (piece.S0 <= 0.0)
    {
      continue;
    }
    const double s = piece.S0;
    EXPECT_LT((a.Point(s - 1e-7) - a.Point(s + 1e-7)).norm(), 1e-5) << "s = " << s;
    EXPECT_GT(a.Tangent(s - 1e-7).dot(a.Tangent(s + 1e-7)), 1.0 - 1e-9) << "s = " << s;
  }
  // Arc length is arc length: the chord over 0.1 mm is 0.1 mm.
  for (double s = 0.0; s + 0.1 < a.GetLength(); s += 7.3)
  {
    EXPECT_NEAR((a.Point(s + 0.1) - a.Point(s)).norm(), 0.1, 1e-4) << "s = " << s;
    EXPECT_NEAR(a.Tangent(s).norm(), 1.0, 1e-9);
  }
}

TEST(PhantomAnatomy, TubeNeverTouchesItself)
{
  const Anatomy& a = Anatomy::Get();
  const double wall = a.GetBody().WallThickness;
  // Locally: every bend is wider than the lumen and its wall.
  for (double s = 0.0; s <= a.GetLength(); s += 0.5)
  {
    if (a.Curvature(s) > 0.0)
    {
      EXPECT_GT(1.0 / a.Curvature(s), a.NominalRadius(s) + wall) << "s = " << s;
    }
  }
  // Globally: parts far apart along the curve stay apart, walls included.
  double worst = 1e9;
  for (double s1 = 0.0; s1 <= a.GetLength(); s1 += 2.0)
  {
    for (double s2 = s1 + 120.0; s2 <= a.GetLength(); s2 += 2.0)
    {
      const double gap =
        (a.Point(s1) - a.Point(s2)).norm() - a.NominalRadius(s1) - a.NominalRadius(s2) - 2.0 * wall;
      worst = std::min(worst, gap);
    }
  }
  EXPECT_GT(worst, 0.0);
}

TEST(PhantomAnatomy, RadiiAreAnatomical)
{
  const Anatomy& a = Anatomy::Get();
  const auto range = [&](const std::string& name, double& lo, double& hi)
  {
    const auto& segment = a.GetSegment(name);
    lo = 1e9;
    hi = 0.0;
    for (double s = segment.Begin; s <= segment.End; s += 0.25)
    {
      lo = std::min(lo, 2.0 * a.InscribedRadius(s));
      hi = std::max(hi, 2.0 * a.NominalRadius(s));
    }
  };
  double lo, hi;
  range("esophagus", lo, hi);
  const auto& esophagus = a.GetSegment("esophagus");
  // Away from the junction's funnel the esophagus is 18-22 mm across.
  for (double s = 0.0; s < esophagus.End - 5.0; s += 1.0)
  {
    EXPECT_GE(2.0 * a.NominalRadius(s), 18.0) << s;
    EXPECT_LE(2.0 * a.NominalRadius(s), 22.0) << s;
  }
  range("pylorus", lo, hi);
  EXPECT_GE(lo, 8.0);
  EXPECT_LE(hi, 12.0);
  double stomachMax = 0.0;
  for (const char* name : { "fundus", "body", "antrum" })
  {
    range(name, lo, hi);
    stomachMax = std::max(stomachMax, hi);
  }
  EXPECT_GE(stomachMax, 70.0);
  EXPECT_LE(stomachMax, 100.0);
  const auto& duodenum = a.GetSegment("duodenum");
  for (double s = duodenum.Begin + 20.0; s <= duodenum.End; s += 1.0)
  {
    EXPECT_NEAR(2.0 * a.NominalRadius(s), 25.0, 2.0) << s;
  }
  // Folds only in the stomach, and they are ridges (the inscribed radius is smaller).
  EXPECT_EQ(a.FoldDepth(10.0), 0.0);
  EXPECT_EQ(a.FoldDepth(duodenum.Begin + 30.0), 0.0);
  const auto& body = a.GetSegment("body");
  const double mid = 0.5 * (body.Begin + body.End);
  EXPECT_GT(a.FoldDepth(mid), 0.03);
  EXPECT_LT(a.InscribedRadius(mid), a.NominalRadius(mid) - 1.0);
}

TEST(PhantomAnatomy, EvaluateAgreesWithTheCentreline)
{
  const Anatomy& a = Anatomy::Get();
  for (double s = 1.0; s < a.GetLength() - 1.0; s += 13.7)
  {
    // Centreline points are inside by their inscribed radius.
    const auto at = a.Evaluate(a.Point(s));
    EXPECT_LE(at.Distance, -a.InscribedRadius(s) + 1e-6) << "s = " << s;
  }
  // Beyond the top of the esophagus, the half ball.
  const Eigen::Vector3d top = a.Point(0.0) - a.Tangent(0.0) * (a.NominalRadius(0.0) + 2.0);
  EXPECT_NEAR(a.Evaluate(top).Distance, 2.0, 1e-9);
}
