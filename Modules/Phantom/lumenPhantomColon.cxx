// The colon of the colon phantom (lumenPhantomTubes.h): a cubic B-spline over control points
// placed like a CT colonography's colon (LPS, mm from the field of view's centre),
// nodes every 1 mm along it, the radius interpolated between the control points' radii, then the
// haustral folds and, optionally, the collapsed stretches.
#include "lumenPhantomTubes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace lumen
{
namespace phantom
{
namespace
{

struct ControlPoint
{
  double X, Y, Z, Radius;
};

// Rectum (start) to cecum (end).
constexpr std::array<ControlPoint, 21> Controls{ {
  { 0, 72, -175, 18 },   // 0 rectum, anal end
  { 0, 62, -118, 20 },   // 1 rectosigmoid junction
  { 40, 20, -128, 16 },  // 2 sigmoid colon
  { 72, -35, -112, 16 }, // 3
  { 50, -72, -70, 16 },  // 4
  { 2, -52, -50, 16 },   // 5
  { 20, -6, -22, 16 },   // 6
  { 70, 10, -52, 16 },   // 7
  { 106, 40, -40, 19 },  // 8 descending colon
  { 112, 44, 70, 20 },   // 9 splenic flexure
  { 106, 36, 138, 22 },  // 10
  { 80, -16, 150, 23 },  // 11 transverse colon
  { 56, -64, 100, 24 },  // 12
  { 30, -80, 26, 24 },   // 13
  { -30, -80, 26, 24 },  // 14
  { -56, -64, 100, 24 }, // 15 hepatic flexure
  { -84, -16, 146, 25 }, // 16
  { -112, 30, 110, 26 }, // 17 ascending colon
  { -114, 30, -8, 26 },  // 18
  { -108, 14, -80, 29 }, // 19 cecum
  { -100, 4, -128, 30 }, // 20 the cecum's blind end
} };

struct Part
{
  const char* Name;
  int Begin, End; ///< control points
};
constexpr std::array<Part, 8> Parts{ { { "rectum", 0, 1 }, { "sigmoid colon", 1, 8 },
  { "descending colon", 8, 9 }, { "splenic flexure", 9, 11 }, { "transverse colon", 11, 15 },
  { "hepatic flexure", 15, 17 }, { "ascending colon", 17, 19 }, { "cecum", 19, 20 } } };

constexpr double FoldSpacing = 25.0; ///< mm between haustral folds
// The lumen is a union of balls along the axis, so a fold can be no narrower than the balls
// beside it allow: a Gaussian of 6 mm sigma, 25 % deep, gives a crease about 3 mm deep.
constexpr double FoldWidth = 6.0;  ///< Gaussian sigma of a fold along the centreline (mm)
constexpr double FoldDepth = 0.25; ///< the radius' dip at a fold (relative)
constexpr double CollapsedRadius = 3.0;
constexpr double CollapsedPlateau = 20.0; ///< mm at CollapsedRadius
constexpr double CollapsedRamp = 10.0;    ///< mm of cosine transition on either side

Eigen::Vector3d At(int i)
{
  const ControlPoint& c = Controls[static_cast<size_t>(std::clamp(i, 0, int(Controls.size()) - 1))];
  return { c.X, c.Y, c.Z };
}

/// Uniform cubic B-spline piece i (of Controls.size() + 1, the end points tripled so the curve
/// starts and ends on them) at u in [0, 1]; the curve passes near, not through, the control
/// points, which keeps its bends wide.
Eigen::Vector3d BSpline(int i, double u)
{
  const Eigen::Vector3d p0 = At(i - 2), p1 = At(i - 1), p2 = At(i), p3 = At(i + 1);
  const double u2 = u * u, u3 = u2 * u;
  return ((1 - u) * (1 - u) * (1 - u) * p0 + (3 * u3 - 6 * u2 + 4) * p1 +
           (-3 * u3 + 3 * u2 + 3 * u + 1) * p2 + u3 * p3) /
    6.0;
}

/// 1 on the plateau, 0 beyond the ramps, a cosine between.
double CollapseWeight(double s, double centre)
{
  const double d = std::abs(s - centre) - CollapsedPlateau / 2.0;
  if (d <= 0.0)
  {
    return 1.0;
  }
  if (d >= CollapsedRamp)
  {
    return 0.0;
  }
  return 0.5 * (1.0 + std::cos(3.14159265358979323846 * d / CollapsedRamp));
}

} // namespace

TubeTree MakeColon(bool collapsed)
{
  // A dense polyline of the curve, and the arc length where it passes nearest each control point.
  std::vector<Eigen::Vector3d> dense;
  std::vector<double> denseS, controlS;
  constexpr int perPiece = 2000;
  const int pieces = static_cast<int>(Controls.size()) + 1;
  for (int i = 0; i < pieces; ++i)
  {
    for (int k = (i == 0 ? 0 : 1); k <= perPiece; ++k)
    {
      const Eigen::Vector3d p = BSpline(i, static_cast<double>(k) / perPiece);
      denseS.push_back(dense.empty() ? 0.0 : denseS.back() + (p - dense.back()).norm());
      dense.push_back(p);
    }
  }
  const double length = denseS.back();
  for (size_t c = 0; c < Controls.size(); ++c)
  {
    size_t nearest = 0;
    for (size_t k = 0; k < dense.size(); ++k)
    {
      if ((dense[k] - At(static_cast<int>(c))).squaredNorm() <
        (dense[nearest] - At(static_cast<int>(c))).squaredNorm())
      {
        nearest = k;
      }
    }
    controlS.push_back(c + 1 == Controls.size() ? length : denseS[nearest]);
  }

  TubeTree tree;
  for (const Part& part : Parts)
  {
    tree.Segments.push_back({ part.Name, 0, controlS[static_cast<size_t>(part.Begin)],
      controlS[static_cast<size_t>(part.End)] });
  }
  std::vector<double> collapseCentres;
  if (collapsed)
  {
    // 25 mm into the descending colon and 40 % along the sigmoid: clear of the seeds (each
    // part's middle), so a front from each seed has to cross the narrow gas channel.
    const TubeSegment& sigmoid = tree.Segments[1];
    const TubeSegment& descending = tree.Segments[2];
    collapseCentres = { sigmoid.Begin + 0.4 * (sigmoid.End - sigmoid.Begin),
      descending.Begin + 25.0 };
  }

  TubeBranch colon;
  colon.Name = "colon";
  colon.Wall = 3.0;
  const int nodes = static_cast<int>(std::ceil(length)) + 1;
  size_t j = 0;
  for (int n = 0; n < nodes; ++n)
  {
    const double s = length * n / (nodes - 1);
    while (j + 2 < denseS.size() && denseS[j + 1] < s)
    {
      ++j;
    }
    const double span = denseS[j + 1] - denseS[j];
    const double u = span > 0.0 ? std::clamp((s - denseS[j]) / span, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d point = dense[j] + u * (dense[j + 1] - dense[j]);
    // The radius: linear between the control points.
    const size_t c =
      static_cast<size_t>(std::upper_bound(controlS.begin(), controlS.end(), s) - controlS.begin());
    const size_t c0 = std::min(c, controlS.size() - 1) - 1;
    const double w = std::clamp((s - controlS[c0]) / (controlS[c0 + 1] - controlS[c0]), 0.0, 1.0);
    double radius = (1.0 - w) * Controls[c0].Radius + w * Controls[c0 + 1].Radius;
    // Haustral folds from the rectosigmoid junction on (the rectum has none).
    if (s > controlS[1])
    {
      const double phase = std::fmod(s - controlS[1], FoldSpacing) - FoldSpacing / 2.0;
      radius *= 1.0 - FoldDepth * std::exp(-0.5 * phase * phase / (FoldWidth * FoldWidth));
    }
    for (double centre : collapseCentres)
    {
      radius += (CollapsedRadius - radius) * CollapseWeight(s, centre);
    }
    colon.Nodes.push_back({ point, radius });
  }
  tree.Branches.push_back(colon);
  tree.Finalise();
  return tree;
}

} // namespace phantom
} // namespace lumen
