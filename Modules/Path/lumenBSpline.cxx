#include "lumenBSpline.h"

#include "lumenError.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <string>

namespace lumen
{
namespace path
{

int FindKnotSpan(int degree, const std::vector<double>& knots, int numberOfControls, double u)
{
  const int n = numberOfControls - 1;
  if (u >= knots[n + 1])
  {
    return n;
  }
  if (u <= knots[degree])
  {
    return degree;
  }
  // Binary search over [degree, n] (Piegl & Tiller A2.1).
  const auto begin = knots.begin() + degree;
  const auto end = knots.begin() + n + 2;
  const auto it = std::upper_bound(begin, end, u);
  return static_cast<int>(it - knots.begin()) - 1;
}

void BasisFunctions(
  int span, double u, int degree, const std::vector<double>& knots, double* values)
{
  // Piegl & Tiller A2.2; degree is small (<= 7), so fixed-size scratch arrays suffice.
  double left[16];
  double right[16];
  values[0] = 1.0;
  for (int j = 1; j <= degree; ++j)
  {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r)
    {
      const double temp = values[r] / (right[r + 1] + left[j - r]);
      values[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    values[j] = saved;
  }
}

void BasisFunctionDerivatives(
  int span, double u, int degree, const std::vector<double>& knots, int order, double* derivatives)
{
  // Piegl & Tiller A2.3.
  const int p = degree;
  double ndu[16][16];
  double left[16];
  double right[16];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j)
  {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r)
    {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j)
  {
    derivatives[j] = ndu[j][p];
  }
  for (int k = 1; k <= order; ++k)
  {
    for (int j = 0; j <= p; ++j)
    {
      derivatives[k * (p + 1) + j] = 0.0;
    }
  }
  const int n = std::min(order, p);
  double a[2][16];
  for (int r = 0; r <= p; ++r)
  {
    int s1 = 0;
    int s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= n; ++k)
    {
      double d = 0.0;
      const int rk = r - k;
      const int pk = p - k;
      if (r >= k)
      {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j)
      {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk)
      {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      derivatives[k * (p + 1) + r] = d;
      std::swap(s1, s2);
    }
  }
  int factor = p;
  for (int k = 1; k <= n; ++k)
  {
    for (int j = 0; j <= p; ++j)
    {
      derivatives[k * (p + 1) + j] *= factor;
    }
    factor *= (p - k);
  }
}

std::vector<double> ChordLengthParameters(const PointMatrix& points)
{
  const Eigen::Index n = points.rows();
  std::vector<double> parameters(static_cast<size_t>(n), 0.0);
  if (n < 2)
  {
    throw lumen::ParameterError(
      "B-spline fit: at least 2 points are needed, got " + std::to_string(n));
  }
  double total = 0.0;
  for (Eigen::Index i = 1; i < n; ++i)
  {
    total += (points.row(i) - points.row(i - 1)).norm();
    parameters[static_cast<size_t>(i)] = total;
  }
  if (!(total > 0.0))
  {
    throw lumen::Error("B-spline fit: all points coincide");
  }
  for (double& u : parameters)
  {
    u /= total;
  }
  parameters.back() = 1.0;
  return parameters;
}

std::vector<double> LeastSquaresKnots(
  const std::vector<double>& parameters, int degree, int numberOfControls)
{
  const int m = static_cast<int>(parameters.size()) - 1; // data points 0..m
  const int n = numberOfControls - 1;                    // controls 0..n
  std::vector<double> knots(static_cast<size_t>(n + degree + 2), 0.0);
  for (int j = 0; j <= degree; ++j)
  {
    knots[static_cast<size_t>(n + 1 + j)] = 1.0;
  }
  const double d = static_cast<double>(m + 1) / static_cast<double>(n - degree + 1);
  for (int j = 1; j <= n - degree; ++j)
  {
    const int i = static_cast<int>(j * d);
    const double alpha = j * d - i;
    knots[static_cast<size_t>(degree + j)] =
      (1.0 - alpha) * parameters[static_cast<size_t>(std::max(i - 1, 0))] +
      alpha * parameters[static_cast<size_t>(std::min(i, m))];
  }
  return knots;
}

BSplineCurve FitBSpline(const PointMatrix& points, const std::vector<double>& parameters,
  int degree, int numberOfControls, const std::vector<double>& weights, std::vector<double> knots)
{
  const int count = static_cast<int>(points.rows());
  if (degree < 1 || degree > 7)
  {
    throw lumen::ParameterError("B-spline fit: degree must be 1..7, got " + std::to_string(degree));
  }
  if (count < degree + 1)
  {
    throw lumen::ParameterError("B-spline fit: degree " + std::to_string(degree) +
      " needs at least " + std::to_string(degree + 1) + " points, got " + std::to_string(count));
  }
  if (numberOfControls < degree + 1 || numberOfControls > count)
  {
    throw lumen::ParameterError("B-spline fit: the number of control points must be between " +
      std::to_string(degree + 1) + " (degree + 1) and " + std::to_string(count) +
      " (the number of points), got " + std::to_string(numberOfControls));
  }
  if (static_cast<int>(parameters.size()) != count ||
    (!weights.empty() && static_cast<int>(weights.size()) != count))
  {
    throw lumen::ParameterError(
      "B-spline fit: parameters and weights must have one entry per point");
  }
  if (knots.empty())
  {
    knots = LeastSquaresKnots(parameters, degree, numberOfControls);
  }
  if (static_cast<int>(knots.size()) != numberOfControls + degree + 1)
  {
    throw lumen::ParameterError(
      "B-spline fit: the knot vector must have controls + degree + 1 entries");
  }

  BSplineCurve curve;
  curve.Degree = degree;
  curve.Knots = knots;
  curve.Controls.resize(numberOfControls, 3);
  const int n = numberOfControls - 1;
  curve.Controls.row(0) = points.row(0);
  curve.Controls.row(n) = points.row(count - 1);
  const int unknowns = n - 1;
  if (unknowns <= 0)
  {
    return curve;
  }

  // Normal equations for the interior control points 1..n-1 over the interior data 1..m-1.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(count) * (degree + 1) * (degree + 1));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 3);
  double basis[16];
  for (int k = 1; k < count - 1; ++k)
  {
    const double u = parameters[static_cast<size_t>(k)];
    const double w = weights.empty() ? 1.0 : weights[static_cast<size_t>(k)];
    const int span = FindKnotSpan(degree, knots, numberOfControls, u);
    BasisFunctions(span, u, degree, knots, basis);
    Eigen::RowVector3d r = points.row(k);
    for (int j = 0; j <= degree; ++j)
    {
      const int index = span - degree + j;
      if (index == 0)
      {
        r -= basis[j] * points.row(0);
      }
      else if (index == n)
      {
        r -= basis[j] * points.row(count - 1);
      }
    }
    for (int a = 0; a <= degree; ++a)
    {
      const int i = span - degree + a;
      if (i < 1 || i > n - 1)
      {
        continue;
      }
      rhs.row(i - 1) += w * basis[a] * r;
      for (int b = 0; b <= degree; ++b)
      {
        const int j = span - degree + b;
        if (j >= 1 && j <= n - 1)
        {
          triplets.emplace_back(i - 1, j - 1, w * basis[a] * basis[b]);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> normal(unknowns, unknowns);
  normal.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>
    solver(normal);
  if (solver.info() != Eigen::Success)
  {
    throw lumen::Error("B-spline fit: the normal equations are singular (a knot span holds no "
                       "data; use fewer control points)");
  }
  const Eigen::MatrixXd solution = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !solution.allFinite())
  {
    throw lumen::Error("B-spline fit: solving the normal equations failed");
  }
  curve.Controls.block(1, 0, unknowns, 3) = solution;
  return curve;
}

Eigen::Vector3d Evaluate(const BSplineCurve& curve, double u, int order)
{
  const int p = curve.Degree;
  const int span = FindKnotSpan(p, curve.Knots, curve.GetNumberOfControls(), u);
  double derivatives[8 * 16];
  BasisFunctionDerivatives(span, u, p, curve.Knots, order, derivatives);
  Eigen::Vector3d result = Eigen::Vector3d::Zero();
  if (order > p)
  {
    return result;
  }
  for (int j = 0; j <= p; ++j)
  {
    result += derivatives[order * (p + 1) + j] * curve.Controls.row(span - p + j).transpose();
  }
  return result;
}

void EvaluateWithDerivative(
  const BSplineCurve& curve, double u, Eigen::Vector3d& point, Eigen::Vector3d& derivative)
{
  const int p = curve.Degree;
  const int span = FindKnotSpan(p, curve.Knots, curve.GetNumberOfControls(), u);
  double derivatives[2 * 16];
  BasisFunctionDerivatives(span, u, p, curve.Knots, 1, derivatives);
  point.setZero();
  derivative.setZero();
  for (int j = 0; j <= p; ++j)
  {
    const Eigen::Vector3d c = curve.Controls.row(span - p + j).transpose();
    point += derivatives[j] * c;
    derivative += derivatives[p + 1 + j] * c;
  }
}

std::vector<double> ArcLengthSamples(
  const BSplineCurve& curve, double step, std::vector<double>& arcLengths)
{
  if (!(step > 0.0))
  {
    throw lumen::ParameterError("path resampling: the step must be > 0 mm");
  }
  // Dense chord table: 32 samples per knot span is far below the resampling step's scale.
  const int spans = std::max(1, curve.GetNumberOfControls() - curve.Degree);
  const int dense = std::max(256, 32 * spans);
  std::vector<double> u(static_cast<size_t>(dense) + 1);
  std::vector<double> s(static_cast<size_t>(dense) + 1, 0.0);
  Eigen::Vector3d previous = Evaluate(curve, 0.0);
  for (int i = 0; i <= dense; ++i)
  {
    u[static_cast<size_t>(i)] = static_cast<double>(i) / dense;
    if (i > 0)
    {
      const Eigen::Vector3d p = Evaluate(curve, u[static_cast<size_t>(i)]);
      s[static_cast<size_t>(i)] = s[static_cast<size_t>(i) - 1] + (p - previous).norm();
      previous = p;
    }
  }
  const double total = s.back();
  std::vector<double> parameters;
  arcLengths.clear();
  const int count = static_cast<int>(std::floor(total / step + 1e-9));
  size_t j = 0;
  for (int k = 0; k <= count; ++k)
  {
    const double target = k * step;
    while (j + 1 < s.size() && s[j + 1] < target)
    {
      ++j;
    }
    const double ds = (j + 1 < s.size()) ? s[j + 1] - s[j] : 0.0;
    const double t = ds > 0.0 ? (target - s[j]) / ds : 0.0;
    const double uj = (j + 1 < u.size()) ? u[j] + t * (u[j + 1] - u[j]) : 1.0;
    parameters.push_back(std::min(uj, 1.0));
    arcLengths.push_back(target);
  }
  if (total - arcLengths.back() > 1e-6 * std::max(1.0, total) || parameters.size() < 2)
  {
    parameters.push_back(1.0);
    arcLengths.push_back(total);
  }
  else
  {
    parameters.back() = 1.0;
  }
  return parameters;
}

void RotationMinimizingFrames(
  const PointMatrix& points, const PointMatrix& tangents, PointMatrix& normals)
{
  const Eigen::Index n = points.rows();
  normals.resize(n, 3);
  if (n == 0)
  {
    return;
  }
  const Eigen::Vector3d t0 = tangents.row(0).transpose();
  // The initial normal: the coordinate axis least aligned with the tangent, made orthogonal.
  Eigen::Index axis = 0;
  t0.cwiseAbs().minCoeff(&axis);
  Eigen::Vector3d r = Eigen::Vector3d::Unit(axis);
  r = (r - r.dot(t0) * t0).normalized();
  normals.row(0) = r.transpose();
  for (Eigen::Index i = 0; i + 1 < n; ++i)
  {
    const Eigen::Vector3d ti = tangents.row(i).transpose();
    const Eigen::Vector3d tn = tangents.row(i + 1).transpose();
    const Eigen::Vector3d v1 = (points.row(i + 1) - points.row(i)).transpose();
    const double c1 = v1.squaredNorm();
    Eigen::Vector3d rl = r;
    Eigen::Vector3d tl = ti;
    if (c1 > 0.0)
    {
      rl = r - (2.0 / c1) * v1.dot(r) * v1;
      tl = ti - (2.0 / c1) * v1.dot(ti) * v1;
    }
    const Eigen::Vector3d v2 = tn - tl;
    const double c2 = v2.squaredNorm();
    Eigen::Vector3d next = c2 > 0.0 ? Eigen::Vector3d(rl - (2.0 / c2) * v2.dot(rl) * v2) : rl;
    // Re-orthogonalise against round-off drift over thousands of samples.
    next = next - next.dot(tn) * tn;
    const double norm = next.norm();
    r = norm > 0.0 ? Eigen::Vector3d(next / norm) : r;
    normals.row(i + 1) = r.transpose();
  }
}

} // namespace path
} // namespace lumen
