// The numerical core of the walk-through path (report, section "automated path"): a clamped
// B-spline of degree p with h+1 control points fitted by least squares to the slice centroids
// D_0..D_n, passing exactly through D_0 and D_n, with chord-length parameters. The normal
// equations (N^T W N) P = N^T W R are banded (bandwidth p) and solved with a sparse Cholesky
// factorisation in natural order, which keeps the band. Algorithms follow Piegl & Tiller, "The
// NURBS Book" (A2.1-A2.3 for the basis, section 9.4.1 for the fit). Rotation-minimising frames
// use the double reflection method of Wang, Juettler, Zheng & Liu (2008).
#ifndef lumenBSpline_h
#define lumenBSpline_h

#include <Eigen/Core>

#include <vector>

namespace lumen
{
namespace path
{

/// n x 3 points, one per row.
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A clamped B-spline curve on [0, 1].
struct BSplineCurve
{
  int Degree = 3;
  /// Non-decreasing, Degree+1 zeros first and Degree+1 ones last; size = controls + Degree + 1.
  std::vector<double> Knots;
  PointMatrix Controls;

  int GetNumberOfControls() const { return static_cast<int>(this->Controls.rows()); }
};

/// The span index i with knots[i] <= u < knots[i+1] (the last non-empty span for u = 1).
int FindKnotSpan(int degree, const std::vector<double>& knots, int numberOfControls, double u);

/// The degree+1 non-zero basis functions N_{span-degree..span}(u) written to `values`.
void BasisFunctions(
  int span, double u, int degree, const std::vector<double>& knots, double* values);

/// Basis functions and their derivatives up to `order`: derivatives[k * (degree + 1) + j] is
/// the k-th derivative of N_{span-degree+j}(u).
void BasisFunctionDerivatives(
  int span, double u, int degree, const std::vector<double>& knots, int order, double* derivatives);

/// Chord-length parameters in [0, 1] (first 0, last 1). Coincident consecutive points get the
/// same parameter; all points coincident is a lumen::Error.
std::vector<double> ChordLengthParameters(const PointMatrix& points);

/// The clamped knot vector for a least-squares fit with `numberOfControls` control points,
/// averaged over the data parameters so every span holds data (Piegl & Tiller eq. 9.68-9.69).
std::vector<double> LeastSquaresKnots(
  const std::vector<double>& parameters, int degree, int numberOfControls);

/// Least-squares fit with the first and last point interpolated. `weights` (empty: all 1)
/// weigh the interior points. `knots` (empty: LeastSquaresKnots) must be clamped and valid
/// for numberOfControls. Throws lumen::ParameterError for a degree below 1, fewer points than
/// the degree needs or more control points than points, and lumen::Error when the system is
/// singular (a knot span without data).
BSplineCurve FitBSpline(const PointMatrix& points, const std::vector<double>& parameters,
  int degree, int numberOfControls, const std::vector<double>& weights = {},
  std::vector<double> knots = {});

/// The curve's point (order 0) or its `order`-th derivative with respect to u at u.
Eigen::Vector3d Evaluate(const BSplineCurve& curve, double u, int order = 0);

/// Positions and first derivatives at once.
void EvaluateWithDerivative(
  const BSplineCurve& curve, double u, Eigen::Vector3d& point, Eigen::Vector3d& derivative);

/// Parameters of samples at a fixed arc-length step from u = 0 to u = 1 (the last sample is
/// u = 1 exactly), found on a dense chord table; `arcLengths` receives each sample's arc length.
std::vector<double> ArcLengthSamples(
  const BSplineCurve& curve, double step, std::vector<double>& arcLengths);

/// Rotation-minimising frames along sampled points with unit tangents: `normals` gets unit
/// vectors perpendicular to the tangents, transported without twist from an initial normal
/// chosen perpendicular to the first tangent.
void RotationMinimizingFrames(
  const PointMatrix& points, const PointMatrix& tangents, PointMatrix& normals);

} // namespace path
} // namespace lumen

#endif
