// The clearance check and refinement of the walk-through path (report, section "automated path":
// the path never leaves the lumen), the numerical core of vtkLumenBSplinePath over plain arrays.
// The least-squares B-spline through the centroids (lumenBSpline.h) is sampled at a fixed
// arc-length step; every sample must lie inside the lumen with a clearance of at least a given
// fraction of the local radius (the centroids' own clearance, interpolated along the curve).
// Where a sample fails, its knot span is refined: a knot at the middle centroid of the span while
// the span holds two centroids and the curve has fewer control points than centroids, else the
// centroids the span's basis reaches weigh four times more (the curve is pulled to them). Then
// the curve is fitted again, up to a number of rounds. The best round (fewest samples outside,
// then the largest clearance ratio) is kept: a round that makes the path worse is undone, three
// rounds without progress end it, and a fit several times longer than the centroids' polyline
// (an ill-conditioned refinement that lost the data) ends it too.
#ifndef lumenPathRefinement_h
#define lumenPathRefinement_h

#include "lumenBSpline.h"
#include "lumenProgress.h"

#include <functional>
#include <set>
#include <vector>

namespace lumen
{
namespace path
{

/// Clearance of a point to the lumen's wall (mm): positive inside, negative outside.
using ClearanceFunction = std::function<double(const Eigen::Vector3d&)>;

struct RefinementOptions
{
  int Degree = 3;
  /// Control points of the first fit (at least Degree + 1, at most the number of centroids).
  int Controls = 4;
  /// Arc-length step of the samples (mm, > 0).
  double Step = 1.0;
  /// Clearance every sample needs, as a fraction of the local radius.
  double MinimumClearanceRatio = 0.3;
  /// Refinement rounds after the first fit before giving up.
  int MaximumRounds = 20;
};

/// The samples of a curve and how they pass the clearance check.
struct PathSamples
{
  std::vector<double> U;          ///< curve parameters, from 0 to 1
  std::vector<double> ArcLengths; ///< mm
  std::vector<double> Clearance;  ///< mm (0 without a clearance function)
  std::vector<double> Radius;     ///< local radius (mm; 0 without radii)
  /// Smallest clearance / radius over the samples (1 or -1 where the radius is 0), its arc length,
  /// and the samples with clearance <= 0.
  double MinimumRatio = 0.0;
  double WorstArc = 0.0;
  int Outside = 0;
};

struct RefinedPath
{
  BSplineCurve Curve;
  PathSamples Samples;
  int Controls = 0;      ///< control points of the kept curve
  int Rounds = 0;        ///< refinement rounds done
  int KnotsInserted = 0; ///< over all rounds
  int WeightsRaised = 0; ///< centroid weights raised, over all rounds
  /// The round kept when it is not the last one (-1 when it is), and whether the round after it
  /// ran away from the centroids.
  int KeptRound = -1;
  bool Diverged = false;
};

/// Linear interpolation at parameter u of per-centroid values given at the centroids'
/// (non-decreasing) parameters; constant beyond the ends.
double InterpolateAtParameter(
  const std::vector<double>& parameters, const std::vector<double>& values, double u);

/// Fills samples.Clearance, MinimumRatio, WorstArc and Outside for `curve` at samples.U (with
/// samples.Radius), and returns the knot spans of the samples that fail the check (clearance <= 0
/// or below `ratio` x radius). Reports progress every 256 samples (so it throws CancelledError
/// when cancelled).
std::set<int> CheckClearance(const BSplineCurve& curve, const ClearanceFunction& clearance,
  double ratio, PathSamples& samples, const Progress& progress = {});

/// One refinement round over the failing `spans` of a fit to `n` centroids at `parameters`: new
/// knots (sorted into `knots`, `controls` grows by their number) and raised `weights`. Returns
/// the number of knots inserted; `weightsRaised` is increased by the weights raised.
int RefineSpans(const std::set<int>& spans, const std::vector<double>& parameters, int degree,
  std::vector<double>& knots, int& controls, std::vector<double>& weights, int& weightsRaised);

/// The least-squares fit to `data` at `parameters` (chord length), sampled at options.Step,
/// with the local `radius` at each centroid (empty: none) interpolated along it; with a
/// `clearance` function, checked and refined round by round as the file's comment says. Reports
/// progress once per round and every 256 samples checked, over all the rounds there may be.
/// Throws what FitBSpline throws, and CancelledError when cancelled.
RefinedPath FitWithClearance(const PointMatrix& data, const std::vector<double>& parameters,
  const std::vector<double>& radius, const ClearanceFunction& clearance,
  const RefinementOptions& options, const Progress& progress = {});

} // namespace path
} // namespace lumen

#endif
