#include "lumenPathRefinement.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <utility>

namespace lumen
{
namespace path
{

double InterpolateAtParameter(
  const std::vector<double>& parameters, const std::vector<double>& values, double u)
{
  const auto it = std::upper_bound(parameters.begin(), parameters.end(), u);
  if (it == parameters.begin())
  {
    return values.front();
  }
  if (it == parameters.end())
  {
    return values.back();
  }
  const size_t j = static_cast<size_t>(it - parameters.begin());
  const double u0 = parameters[j - 1];
  const double u1 = parameters[j];
  const double t = u1 > u0 ? (u - u0) / (u1 - u0) : 0.0;
  return (1.0 - t) * values[j - 1] + t * values[j];
}

std::set<int> CheckClearance(const BSplineCurve& curve, const ClearanceFunction& clearance,
  double ratio, PathSamples& samples, const Progress& progress)
{
  std::set<int> badSpans;
  samples.MinimumRatio = std::numeric_limits<double>::max();
  samples.Outside = 0;
  const int controls = curve.GetNumberOfControls();
  for (size_t k = 0; k < samples.U.size(); ++k)
  {
    if (k % 256 == 255)
    {
      progress.Report(static_cast<double>(k) / samples.U.size());
    }
    const double c = clearance(Evaluate(curve, samples.U[k]));
    samples.Clearance[k] = c;
    const double radius = samples.Radius[k];
    const double r = radius > 0.0 ? c / radius : (c > 0.0 ? 1.0 : -1.0);
    if (r < samples.MinimumRatio)
    {
      samples.MinimumRatio = r;
      samples.WorstArc = samples.ArcLengths[k];
    }
    samples.Outside += c <= 0.0;
    if (c <= 0.0 || c < ratio * radius)
    {
      badSpans.insert(FindKnotSpan(curve.Degree, curve.Knots, controls, samples.U[k]));
    }
  }
  return badSpans;
}

int RefineSpans(const std::set<int>& spans, const std::vector<double>& parameters, int degree,
  std::vector<double>& knots, int& controls, std::vector<double>& weights, int& weightsRaised)
{
  const int n = static_cast<int>(parameters.size());
  std::vector<double> newKnots;
  for (const int span : spans)
  {
    const size_t s = static_cast<size_t>(span);
    std::vector<int> inside;
    for (int i = 0; i < n; ++i)
    {
      const double u = parameters[static_cast<size_t>(i)];
      if (u >= knots[s] && u < knots[s + 1])
      {
        inside.push_back(i);
      }
    }
    if (inside.size() >= 2 && controls + static_cast<int>(newKnots.size()) < n)
    {
      const double mid = parameters[static_cast<size_t>(inside[inside.size() / 2])];
      if (mid > knots[s])
      {
        newKnots.push_back(mid);
        continue;
      }
    }
    // No room for a knot: pull the curve to the centroids this span's basis reaches.
    const double lo = knots[static_cast<size_t>(std::max(0, span - degree))];
    const double hi =
      knots[static_cast<size_t>(std::min<int>(span + degree + 1, knots.size() - 1))];
    for (int i = 0; i < n; ++i)
    {
      const double u = parameters[static_cast<size_t>(i)];
      if (u >= lo && u <= hi)
      {
        weights[static_cast<size_t>(i)] *= 4.0;
        ++weightsRaised;
      }
    }
  }
  knots.insert(knots.end(), newKnots.begin(), newKnots.end());
  std::sort(knots.begin(), knots.end());
  controls += static_cast<int>(newKnots.size());
  return static_cast<int>(newKnots.size());
}

namespace
{
/// The curve's samples at the step, with the local radius interpolated at each.
PathSamples Sample(const BSplineCurve& curve, const std::vector<double>& parameters,
  const std::vector<double>& radius, double step)
{
  PathSamples samples;
  samples.U = ArcLengthSamples(curve, step, samples.ArcLengths);
  samples.Clearance.assign(samples.U.size(), 0.0);
  samples.Radius.assign(samples.U.size(), 0.0);
  if (!radius.empty())
  {
    for (size_t k = 0; k < samples.U.size(); ++k)
    {
      samples.Radius[k] = InterpolateAtParameter(parameters, radius, samples.U[k]);
    }
  }
  return samples;
}

/// Better: fewer samples outside, then a larger smallest clearance ratio.
bool Better(const PathSamples& a, const PathSamples& b)
{
  return a.Outside < b.Outside || (a.Outside == b.Outside && a.MinimumRatio > b.MinimumRatio);
}
} // namespace

RefinedPath FitWithClearance(const PointMatrix& data, const std::vector<double>& parameters,
  const std::vector<double>& radius, const ClearanceFunction& clearance,
  const RefinementOptions& options, const Progress& progress)
{
  const int n = static_cast<int>(data.rows());
  const int p = options.Degree;
  int controls = options.Controls;
  std::vector<double> weights(static_cast<size_t>(n), 1.0);
  std::vector<double> knots = LeastSquaresKnots(parameters, p, controls);
  RefinedPath result;
  // The length of the centroid polyline: a fit several times longer has lost the data (an
  // ill-conditioned refinement), and its far-off samples make the clearance check slow.
  double dataLength = 0.0;
  for (int i = 0; i + 1 < n; ++i)
  {
    dataLength += (data.row(i + 1) - data.row(i)).norm();
  }
  const double rounds = options.MaximumRounds + 1.0;
  // The best round so far: a refinement that makes the path worse is undone, and a few rounds
  // without progress end it.
  std::unique_ptr<RefinedPath> best;
  int bestRound = 0;
  for (int round = 0;; ++round)
  {
    progress.Report(round / rounds);
    BSplineCurve curve = FitBSpline(data, parameters, p, controls, weights, knots);
    PathSamples samples = Sample(curve, parameters, radius, options.Step);
    if (best && !samples.ArcLengths.empty() &&
      samples.ArcLengths.back() > 3.0 * dataLength + 10.0 * options.Step)
    {
      result.Diverged = true;
      break;
    }
    if (!clearance)
    {
      result.Curve = std::move(curve);
      result.Samples = std::move(samples);
      result.Controls = controls;
      return result;
    }
    const std::set<int> badSpans = CheckClearance(curve, clearance, options.MinimumClearanceRatio,
      samples, progress.Sub(round / rounds, (round + 1) / rounds));
    if (!best || Better(samples, best->Samples))
    {
      best = std::make_unique<RefinedPath>();
      best->Curve = std::move(curve);
      best->Samples = std::move(samples);
      best->Controls = controls;
      best->Rounds = round;
      bestRound = round;
    }
    if (badSpans.empty() || round >= options.MaximumRounds || round - bestRound >= 3)
    {
      break;
    }
    ++result.Rounds;
    result.KnotsInserted +=
      RefineSpans(badSpans, parameters, p, knots, controls, weights, result.WeightsRaised);
  }
  result.Curve = std::move(best->Curve);
  result.Samples = std::move(best->Samples);
  result.Controls = best->Controls;
  result.KeptRound = best->Rounds != result.Rounds ? best->Rounds : -1;
  return result;
}

} // namespace path
} // namespace lumen
