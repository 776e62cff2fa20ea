// The path's clearance check and refinement (lumenPathRefinement.h) alone, on tubes whose wall is
// known analytically: the clearance of a point is the tube's radius minus its distance to the
// centreline, so every expected value is exact.
#include "lumenError.h"
#include "lumenPathRefinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

using lumen::path::PointMatrix;

namespace
{
/// The L-shaped centreline of TestBSplinePath.cxx: down the z axis to z = 8, a quarter circle of
/// radius 8 into the x axis, along it to x = 88 (t in [0, 3]).
Eigen::Vector3d LCentreline(double t)
{
  if (t < 1.0)
  {
    return Eigen::Vector3d(0, 0, 80 * (1 - t) + 8);
  }
  if (t < 2.0)
  {
    const double a = 0.5 * M_PI * (t - 1.0);
    return Eigen::Vector3d(8 - 8 * std::cos(a), 0, 8 - 8 * std::sin(a));
  }
  return Eigen::Vector3d(8 + 80 * (t - 2.0), 0, 0);
}

/// Clearance in a tube of radius 5 around the L: 5 minus the distance to the centreline, taken
/// over its points every 0.0005 in t (0.04 mm apart, far below the tolerances used).
lumen::path::ClearanceFunction LTubeClearance()
{
  auto centre = std::make_shared<std::vector<Eigen::Vector3d>>();
  for (int i = 0; i <= 6000; ++i)
  {
    centre->push_back(LCentreline(i * 0.0005));
  }
  return [centre](const Eigen::Vector3d& x)
  {
    double best = std::numeric_limits<double>::max();
    for (const Eigen::Vector3d& c : *centre)
    {
      best = std::min(best, (x - c).squaredNorm());
    }
    return 5.0 - std::sqrt(best);
  };
}

/// Clearance in a straight tube of radius 5 along the z axis.
double StraightTubeClearance(const Eigen::Vector3d& x)
{
  return 5.0 - std::hypot(x.x(), x.y());
}

/// 26 centroids on the L's centreline, evenly spaced along it (6.5 mm apart) as the slice
/// centroids of its tube would be.
PointMatrix LCentroids()
{
  const double arc = 4.0 * M_PI;
  PointMatrix data(26, 3);
  for (int i = 0; i < 26; ++i)
  {
    const double s = 5.0 + 6.5 * i;
    const double t = s < 80.0 ? s / 80.0
      : s < 80.0 + arc        ? 1.0 + (s - 80.0) / arc
                              : 2.0 + (s - 80.0 - arc) / 80.0;
    data.row(i) = LCentreline(t).transpose();
  }
  return data;
}

lumen::path::RefinementOptions FiveControls()
{
  lumen::path::RefinementOptions options;
  options.Degree = 3;
  options.Controls = 5;
  options.Step = 1.0;
  options.MinimumClearanceRatio = 0.3;
  return options;
}
} // namespace

TEST(PathRefinement, InterpolateAtParameterIsLinearAndConstantBeyondTheEnds)
{
  const std::vector<double> u{ 0.0, 0.25, 0.25, 1.0 };
  const std::vector<double> v{ 2.0, 4.0, 6.0, 9.0 };
  EXPECT_DOUBLE_EQ(lumen::path::InterpolateAtParameter(u, v, -1.0), 2.0);
  EXPECT_DOUBLE_EQ(lumen::path::InterpolateAtParameter(u, v, 0.125), 3.0);
  // At a repeated parameter the later value holds.
  EXPECT_DOUBLE_EQ(lumen::path::InterpolateAtParameter(u, v, 0.25), 6.0);
  EXPECT_DOUBLE_EQ(lumen::path::InterpolateAtParameter(u, v, 0.625), 7.5);
  EXPECT_DOUBLE_EQ(lumen::path::InterpolateAtParameter(u, v, 2.0), 9.0);
}

TEST(PathRefinement, RefineSpansInsertsAKnotAtTheSpansMiddleCentroid)
{
  // 11 centroids at u = 0, 0.1, ..., 1 and one cubic span: the knot goes to the sixth centroid.
  std::vector<double> parameters;
  for (int i = 0; i <= 10; ++i)
  {
    parameters.push_back(i / 10.0);
  }
  std::vector<double> knots{ 0, 0, 0, 0, 1, 1, 1, 1 };
  int controls = 4;
  std::vector<double> weights(11, 1.0);
  int raised = 0;
  EXPECT_EQ(lumen::path::RefineSpans({ 3 }, parameters, 3, knots, controls, weights, raised), 1);
  EXPECT_EQ(controls, 5);
  EXPECT_EQ(raised, 0);
  const std::vector<double> expected{ 0, 0, 0, 0, 0.5, 1, 1, 1, 1 };
  ASSERT_EQ(knots.size(), expected.size());
  for (size_t i = 0; i < knots.size(); ++i)
  {
    EXPECT_DOUBLE_EQ(knots[i], expected[i]) << i;
  }
}

TEST(PathRefinement, RefineSpansRaisesWeightsWhenNoKnotFits)
{
  // As many control points as centroids: no knot can go in, the span's centroids weigh more.
  const std::vector<double> parameters{ 0.0, 0.3, 0.6, 1.0 };
  std::vector<double> knots{ 0, 0, 0, 0, 1, 1, 1, 1 };
  int controls = 4;
  std::vector<double> weights(4, 1.0);
  int raised = 0;
  EXPECT_EQ(lumen::path::RefineSpans({ 3 }, parameters, 3, knots, controls, weights, raised), 0);
  EXPECT_EQ(controls, 4);
  EXPECT_EQ(raised, 4);
  for (double w : weights)
  {
    EXPECT_DOUBLE_EQ(w, 4.0);
  }
}

TEST(PathRefinement, RefinementBringsACutCornerBackWithinClearance)
{
  const PointMatrix data = LCentroids();
  const std::vector<double> parameters = lumen::path::ChordLengthParameters(data);
  const std::vector<double> radius(26, 5.0);
  const lumen::path::ClearanceFunction clearance = LTubeClearance();

  // Five control points cut the corner: inside, but nearer the wall than 0.3 x the radius.
  lumen::path::RefinementOptions options = FiveControls();
  options.MaximumRounds = 0;
  const lumen::path::RefinedPath unrefined =
    lumen::path::FitWithClearance(data, parameters, radius, clearance, options);
  EXPECT_EQ(unrefined.Rounds, 0);
  EXPECT_LT(unrefined.Samples.MinimumRatio, 0.3);
  EXPECT_GT(unrefined.Samples.MinimumRatio, 0.0);

  options.MaximumRounds = 20;
  const lumen::path::RefinedPath refined =
    lumen::path::FitWithClearance(data, parameters, radius, clearance, options);
  EXPECT_GE(refined.Rounds, 1);
  EXPECT_GE(refined.KnotsInserted, 1);
  EXPECT_EQ(refined.Controls, 5 + refined.KnotsInserted);
  EXPECT_EQ(refined.Curve.GetNumberOfControls(), refined.Controls);
  EXPECT_EQ(refined.Samples.Outside, 0);
  EXPECT_GE(refined.Samples.MinimumRatio, 0.3);
  // Every sample, checked again here, has the clearance; the samples are a step apart.
  ASSERT_GT(refined.Samples.U.size(), 150u);
  for (size_t k = 0; k < refined.Samples.U.size(); ++k)
  {
    const Eigen::Vector3d x = lumen::path::Evaluate(refined.Curve, refined.Samples.U[k]);
    EXPECT_GE(clearance(x), 0.3 * 5.0) << k;
    EXPECT_DOUBLE_EQ(refined.Samples.Clearance[k], clearance(x)) << k;
    EXPECT_DOUBLE_EQ(refined.Samples.Radius[k], 5.0) << k;
  }
  EXPECT_DOUBLE_EQ(refined.Samples.ArcLengths[1] - refined.Samples.ArcLengths[0], 1.0);
  // The spline still passes through the first and last centroid.
  EXPECT_LT((lumen::path::Evaluate(refined.Curve, 0.0) - data.row(0).transpose()).norm(), 1e-12);
  EXPECT_LT((lumen::path::Evaluate(refined.Curve, 1.0) - data.row(25).transpose()).norm(), 1e-12);
}

TEST(PathRefinement, CentroidsOutsideTheLumenCannotBeRefinedAndSaySo)
{
  // A straight tube whose centroids between z = 45 and 55 are pulled off the axis through the
  // wall (x = 6, radius 5): no fit near them is inside, so the refinement ends without success,
  // within its rounds, and keeps its best round.
  PointMatrix data(41, 3);
  for (int i = 0; i < 41; ++i)
  {
    const double z = 2.5 * i;
    data.row(i) << (z >= 45.0 && z <= 55.0 ? 6.0 : 0.0), 0.0, z;
  }
  const std::vector<double> parameters = lumen::path::ChordLengthParameters(data);
  const std::vector<double> radius(41, 5.0);
  lumen::path::RefinementOptions options = FiveControls();
  options.Controls = 14;
  options.MaximumRounds = 10;
  const lumen::path::RefinedPath refined =
    lumen::path::FitWithClearance(data, parameters, radius, StraightTubeClearance, options);
  EXPECT_GE(refined.Rounds, 1);
  EXPECT_LE(refined.Rounds, 10);
  EXPECT_GT(refined.Samples.Outside, 0);
  EXPECT_LT(refined.Samples.MinimumRatio, 0.0);
  int outside = 0;
  for (size_t k = 0; k < refined.Samples.U.size(); ++k)
  {
    outside +=
      StraightTubeClearance(lumen::path::Evaluate(refined.Curve, refined.Samples.U[k])) <= 0.0;
  }
  EXPECT_EQ(outside, refined.Samples.Outside);
  EXPECT_LT((lumen::path::Evaluate(refined.Curve, 0.0) - data.row(0).transpose()).norm(), 1e-12);
  EXPECT_LT((lumen::path::Evaluate(refined.Curve, 1.0) - data.row(40).transpose()).norm(), 1e-12);
}

TEST(PathRefinement, WithoutAClearanceFunctionTheFitIsOnlySampled)
{
  const PointMatrix data = LCentroids();
  const std::vector<double> parameters = lumen::path::ChordLengthParameters(data);
  const lumen::path::RefinedPath fit =
    lumen::path::FitWithClearance(data, parameters, {}, {}, FiveControls());
  EXPECT_EQ(fit.Rounds, 0);
  EXPECT_EQ(fit.Controls, 5);
  EXPECT_EQ(fit.Samples.Outside, 0);
  EXPECT_EQ(fit.Samples.MinimumRatio, 0.0);
  ASSERT_FALSE(fit.Samples.U.empty());
  EXPECT_EQ(fit.Samples.U.front(), 0.0);
  EXPECT_EQ(fit.Samples.U.back(), 1.0);
  for (double r : fit.Samples.Radius)
  {
    EXPECT_EQ(r, 0.0);
  }
}

TEST(PathRefinement, CancelStopsTheRoundsAndProgressOnlyGrows)
{
  const PointMatrix data = LCentroids();
  const std::vector<double> parameters = lumen::path::ChordLengthParameters(data);
  const std::vector<double> radius(26, 5.0);
  const lumen::path::ClearanceFunction clearance = LTubeClearance();
  // Uncancelled: progress from the first round on, never backwards, within [0, 1].
  std::vector<double> told;
  const lumen::Progress watched([&](double f, const std::string&) { told.push_back(f); });
  const lumen::path::RefinedPath refined =
    lumen::path::FitWithClearance(data, parameters, radius, clearance, FiveControls(), watched);
  ASSERT_GE(told.size(), static_cast<size_t>(refined.Rounds + 1));
  for (size_t i = 0; i < told.size(); ++i)
  {
    EXPECT_GE(told[i], 0.0);
    EXPECT_LE(told[i], 1.0);
    EXPECT_TRUE(i == 0 || told[i] >= told[i - 1]) << i;
  }
  // Cancelled at the second report (the second round): CancelledError, no third report.
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  int reports = 0;
  const lumen::Progress cancelling(
    [&](double, const std::string&)
    {
      if (++reports == 1)
      {
        *cancel = true;
      }
    },
    cancel);
  EXPECT_THROW(
    lumen::path::FitWithClearance(data, parameters, radius, clearance, FiveControls(), cancelling),
    lumen::CancelledError);
  EXPECT_EQ(reports, 1);
}
