// The B-spline maths against analytic cases: partition of unity, end interpolation, derivatives
// against finite differences, exact reproduction of a polynomial, rotation-minimising frames.
#include "lumenBSpline.h"
#include "lumenError.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

using namespace lumen::path;

namespace
{
PointMatrix SamplePoints(int n, const std::function<Eigen::Vector3d(double)>& f)
{
  PointMatrix points(n, 3);
  for (int i = 0; i < n; ++i)
  {
    points.row(i) = f(static_cast<double>(i) / (n - 1)).transpose();
  }
  return points;
}
} // namespace

TEST(BSpline, BasisFunctionsSumToOneAndAreNonNegative)
{
  for (int degree = 1; degree <= 5; ++degree)
  {
    std::vector<double> u(40);
    for (size_t i = 0; i < u.size(); ++i)
    {
      u[i] = std::pow(static_cast<double>(i) / (u.size() - 1), 1.7); // uneven parameters
    }
    const int controls = 11;
    const std::vector<double> knots = LeastSquaresKnots(u, degree, controls);
    ASSERT_EQ(static_cast<int>(knots.size()), controls + degree + 1);
    for (double x = 0.0; x <= 1.0; x += 0.0137)
    {
      const int span = FindKnotSpan(degree, knots, controls, x);
      EXPECT_LE(knots[span], x);
      double values[16];
      BasisFunctions(span, x, degree, knots, values);
      double sum = 0.0;
      for (int j = 0; j <= degree; ++j)
      {
        EXPECT_GE(values[j], -1e-14);
        sum += values[j];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12) << "degree " << degree << " u " << x;
    }
  }
}

TEST(BSpline, FitInterpolatesTheEndsExactly)
{
  const auto f = [](double t) { return Eigen::Vector3d(std::sin(3 * t), t * t, std::cos(2 * t)); };
  PointMatrix points = SamplePoints(57, f);
  points(10, 0) += 0.3; // noise inside must not move the ends
  const auto u = ChordLengthParameters(points);
  const BSplineCurve curve = FitBSpline(points, u, 3, 12);
  EXPECT_EQ((Evaluate(curve, 0.0) - points.row(0).transpose()).norm(), 0.0);
  EXPECT_LT((Evaluate(curve, 1.0) - points.row(56).transpose()).norm(), 1e-14);
}

TEST(BSpline, FitReproducesACubicExactly)
{
  // A cubic polynomial lies in the spline space whatever the knots: least squares recovers it.
  const auto f = [](double t)
  { return Eigen::Vector3d(1 + 2 * t - t * t * t, 3 * t * t, -t + 0.5 * t * t * t); };
  const int n = 80;
  PointMatrix points = SamplePoints(n, f);
  std::vector<double> u(n);
  for (int i = 0; i < n; ++i)
  {
    u[i] = static_cast<double>(i) / (n - 1);
  }
  const BSplineCurve curve = FitBSpline(points, u, 3, 9);
  for (double t = 0.0; t <= 1.0; t += 0.01)
  {
    EXPECT_LT((Evaluate(curve, t) - f(t)).norm(), 1e-10) << t;
  }
}

TEST(BSpline, DerivativeMatchesFiniteDifferences)
{
  const auto f = [](double t) { return Eigen::Vector3d(std::cos(5 * t), std::sin(5 * t), t); };
  PointMatrix points = SamplePoints(60, f);
  const BSplineCurve curve = FitBSpline(points, ChordLengthParameters(points), 3, 15);
  const double h = 1e-6;
  for (double t = 0.05; t < 0.95; t += 0.0713)
  {
    const Eigen::Vector3d fd = (Evaluate(curve, t + h) - Evaluate(curve, t - h)) / (2 * h);
    const Eigen::Vector3d d1 = Evaluate(curve, t, 1);
    EXPECT_LT((fd - d1).norm(), 1e-5 * std::max(1.0, d1.norm())) << t;
    const Eigen::Vector3d fd2 =
      (Evaluate(curve, t + 1e-4, 1) - Evaluate(curve, t - 1e-4, 1)) / 2e-4;
    EXPECT_LT((fd2 - Evaluate(curve, t, 2)).norm(), 1e-3 * std::max(1.0, fd2.norm())) << t;
    Eigen::Vector3d p;
    Eigen::Vector3d d;
    EvaluateWithDerivative(curve, t, p, d);
    EXPECT_LT((d - d1).norm(), 1e-12);
    EXPECT_LT((p - Evaluate(curve, t)).norm(), 1e-12);
  }
}

TEST(BSpline, TooFewPointsOrControlsAreParameterErrors)
{
  PointMatrix points = SamplePoints(3, [](double t) { return Eigen::Vector3d(t, 0, 0); });
  const auto u = ChordLengthParameters(points);
  EXPECT_THROW(FitBSpline(points, u, 3, 4), lumen::ParameterError); // degree 3 needs 4 points
  EXPECT_THROW(FitBSpline(points, u, 1, 4), lumen::ParameterError); // more controls than points
  EXPECT_THROW(FitBSpline(points, u, 0, 2), lumen::ParameterError);
  PointMatrix same = PointMatrix::Ones(5, 3);
  EXPECT_THROW(ChordLengthParameters(same), lumen::Error);
}

TEST(BSpline, ArcLengthSamplesAreEvenlySpaced)
{
  PointMatrix points = SamplePoints(50, [](double t) { return Eigen::Vector3d(100 * t, 0, 0); });
  const BSplineCurve curve = FitBSpline(points, ChordLengthParameters(points), 3, 8);
  std::vector<double> s;
  const auto u = ArcLengthSamples(curve, 2.5, s);
  ASSERT_EQ(u.size(), 41u);
  for (size_t k = 0; k < u.size(); ++k)
  {
    EXPECT_NEAR(Evaluate(curve, u[k]).x(), 2.5 * k, 1e-3);
    EXPECT_NEAR(s[k], 2.5 * k, 1e-9);
  }
  EXPECT_EQ(u.back(), 1.0);
}

TEST(BSpline, RotationMinimizingFramesDoNotTwistOnAHelix)
{
  // A rotation-minimising frame has no twist about the tangent from one sample to the next
  // (up to the double reflection method's fourth-order error).
  const int n = 2000;
  PointMatrix points(n, 3);
  PointMatrix tangents(n, 3);
  const double a = 10.0;
  const double b = 3.0;
  for (int i = 0; i < n; ++i)
  {
    const double t = 4 * M_PI * i / (n - 1);
    points.row(i) << a * std::cos(t), a * std::sin(t), b * t;
    tangents.row(i) = Eigen::RowVector3d(-a * std::sin(t), a * std::cos(t), b).normalized();
  }
  PointMatrix normals;
  RotationMinimizingFrames(points, tangents, normals);
  for (int i = 0; i + 1 < n; ++i)
  {
    EXPECT_NEAR(normals.row(i).dot(tangents.row(i)), 0.0, 1e-9);
    EXPECT_NEAR(normals.row(i).norm(), 1.0, 1e-12);
    const Eigen::Vector3d t0 = tangents.row(i).transpose();
    const Eigen::Vector3d t1 = tangents.row(i + 1).transpose();
    const Eigen::Vector3d n0 = normals.row(i).transpose();
    const Eigen::Vector3d n1 = normals.row(i + 1).transpose();
    // Transport n0 by the minimal rotation t0 -> t1, then compare with n1: the residual twist
    // about t1 must be zero for a rotation-minimising frame.
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(t0, t1);
    const Eigen::Vector3d moved = q * n0;
    const double twist = std::atan2(moved.cross(n1).dot(t1), moved.dot(n1));
    EXPECT_LT(std::abs(twist), 1e-4) << i;
  }
}
