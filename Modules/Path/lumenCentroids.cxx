#include "lumenCentroids.h"

#include "lumenError.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <sstream>

namespace lumen
{
namespace path
{

namespace
{
constexpr double Pi = 3.14159265358979323846;

std::string FormatPoint(const Eigen::Vector3d& p)
{
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

SliceCentroid MakeCentroid(const ContourLoop& loop, const Eigen::Vector3d& normal)
{
  SliceCentroid c;
  c.Point = loop.Centroid;
  c.Normal = normal;
  c.Area = loop.Area;
  c.Perimeter = loop.Perimeter;
  c.EquivalentRadius = std::sqrt(loop.Area / Pi);
  for (const auto& p : loop.Points)
  {
    c.Extent = std::max(c.Extent, (p - loop.Centroid).norm());
  }
  return c;
}

/// Cuts the plane through `origin` and picks the closed loop containing it (the smallest when
/// nested), growing the search ball while open chains show that a loop may reach beyond it.
/// Without a containing loop, the nearest closed loop within `maxDistance` is taken. With
/// `seeds` (the last loop's triangles) and the index's adjacency, the contour near them is traced
/// first and taken when it is closed and contains the origin; the cut is the fallback.
bool ChooseLoop(const MeshSliceIndex& index, const Eigen::Vector3d& origin,
  const Eigen::Vector3d& normal, double& ball, double maxDistance, ContourLoop& chosen, int& planes,
  const std::vector<int>* seeds = nullptr, int* tracedPlanes = nullptr)
{
  // Without a loop to start from and without the hierarchy (whose cut would scan every
  // triangle), start the trace at the nearest vertex.
  std::vector<int> near;
  if ((!seeds || seeds->empty()) && index.HasAdjacency() && !index.HasHierarchy())
  {
    near = index.SeedsNear(origin);
    seeds = &near;
  }
  if (seeds && index.HasAdjacency())
  {
    ContourLoop traced;
    if (index.Trace(origin, normal, *seeds, traced) && LoopContains(traced.Points, normal, origin))
    {
      ++planes;
      if (tracedPlanes)
      {
        ++*tracedPlanes;
      }
      chosen = std::move(traced);
      return true;
    }
  }
  const double limit = 2.0 * index.GetDiagonal();
  while (true)
  {
    const PlaneCut cut = index.Cut(origin, normal, origin, ball);
    ++planes;
    const ContourLoop* best = nullptr;
    double bestArea = std::numeric_limits<double>::max();
    bool anyOpen = false;
    for (const ContourLoop& loop : cut.Loops)
    {
      if (!loop.Closed)
      {
        anyOpen = true;
        continue;
      }
      if (loop.Area < bestArea && LoopContains(loop.Points, normal, origin))
      {
        best = &loop;
        bestArea = loop.Area;
      }
    }
    if (best)
    {
      chosen = *best;
      return true;
    }
    // Open chains may close beyond the ball; no cut at all may mean the ball is inside the
    // lumen, short of its wall.
    if ((anyOpen || cut.Loops.empty()) && ball > 0.0 && ball < limit)
    {
      ball *= 2.0;
      continue;
    }
    double bestDistance = maxDistance;
    for (const ContourLoop& loop : cut.Loops)
    {
      const double d = (loop.Centroid - origin).norm();
      if (loop.Closed && d < bestDistance)
      {
        best = &loop;
        bestDistance = d;
      }
    }
    if (best)
    {
      chosen = *best;
      return true;
    }
    return false;
  }
}
} // namespace

double NearestVertexDistance(const std::vector<double>& points, const Eigen::Vector3d& at)
{
  double best = std::numeric_limits<double>::max();
  for (size_t i = 0; i + 2 < points.size(); i += 3)
  {
    const double d = (Eigen::Vector3d(points[i], points[i + 1], points[i + 2]) - at).squaredNorm();
    best = std::min(best, d);
  }
  return std::sqrt(best);
}

bool InitialDirection(const MeshSliceIndex& index, const Eigen::Vector3d& at,
  const std::optional<Eigen::Vector3d>& towards, Eigen::Vector3d& direction,
  const Progress& progress)
{
  const double diagonal = index.GetDiagonal();
  const auto areaOf = [&](const Eigen::Vector3d& normal)
  {
    double ball = 0.05 * diagonal;
    ContourLoop loop;
    int planes = 0;
    if (!ChooseLoop(index, at, normal, ball, 0.0, loop, planes))
    {
      return std::numeric_limits<double>::infinity();
    }
    return loop.Area;
  };
  // A Fibonacci hemisphere of candidate normals, then a local refinement at shrinking angles.
  const int candidates = 64;
  double bestArea = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = Eigen::Vector3d::UnitZ();
  for (int i = 0; i < candidates; ++i)
  {
    progress.Report(0.5 * i / candidates);
    const double z = 1.0 - (i + 0.5) / candidates;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = i * Pi * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d n(r * std::cos(phi), r * std::sin(phi), z);
    const double area = areaOf(n);
    if (area < bestArea)
    {
      bestArea = area;
      best = n;
    }
  }
  if (!std::isfinite(bestArea))
  {
    return false;
  }
  for (double angle = 0.15; angle > 0.002; angle *= 0.5)
  {
    // Seven halvings from 0.15 to 0.002.
    progress.Report(0.5 + 0.5 * std::log(0.15 / angle) / std::log(128.0));
    bool improved = true;
    while (improved)
    {
      improved = false;
      Eigen::Index axis = 0;
      best.cwiseAbs().minCoeff(&axis);
      const Eigen::Vector3d u = Eigen::Vector3d::Unit(axis).cross(best).normalized();
      const Eigen::Vector3d v = best.cross(u);
      for (int k = 0; k < 8; ++k)
      {
        progress.CheckCancelled();
        const double a = 2.0 * Pi * k / 8;
        const Eigen::Vector3d n =
          (best + std::tan(angle) * (std::cos(a) * u + std::sin(a) * v)).normalized();
        const double area = areaOf(n);
        if (area < bestArea * (1.0 - 1e-9))
        {
          bestArea = area;
          best = n;
          improved = true;
        }
      }
    }
  }
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  if (towards)
  {
    target = *towards;
  }
  else
  {
    const std::vector<double>& points = index.GetPoints();
    for (size_t i = 0; i + 2 < points.size(); i += 3)
    {
      target += Eigen::Vector3d(points[i], points[i + 1], points[i + 2]);
    }
    target /= std::max<size_t>(1, points.size() / 3);
  }
  direction = (target - at).dot(best) >= 0.0 ? best : Eigen::Vector3d(-best);
  return true;
}

std::pair<int, int> FarthestVerticesAlongSurface(const std::vector<double>& points,
  const std::vector<std::array<int, 3>>& triangles, double& geodesicLength, size_t& unreached,
  const Progress& progress)
{
  const int n = static_cast<int>(points.size() / 3);
  geodesicLength = 0.0;
  unreached = 0;
  if (n == 0 || triangles.empty())
  {
    return { -1, -1 };
  }
  // Undirected edge lists in CSR form (each triangle edge both ways; duplicates are harmless).
  // The edge lists take about as long as the two sweeps: a fifth of the progress.
  constexpr size_t reportEvery = size_t(1) << 18;
  std::vector<int> degree(static_cast<size_t>(n) + 1, 0);
  for (size_t i = 0; i < triangles.size(); ++i)
  {
    if (i % reportEvery == 0)
    {
      progress.Report(0.1 * i / triangles.size());
    }
    const auto& t = triangles[i];
    for (int k = 0; k < 3; ++k)
    {
      ++degree[static_cast<size_t>(t[k])];
      ++degree[static_cast<size_t>(t[(k + 1) % 3])];
    }
  }
  std::vector<int> start(static_cast<size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i)
  {
    start[static_cast<size_t>(i) + 1] =
      start[static_cast<size_t>(i)] + degree[static_cast<size_t>(i)];
  }
  std::vector<int> fill(start.begin(), start.end() - 1);
  // Not zeroed: the loop below writes every entry (and reports progress while it touches the
  // memory first, which costs as much as the writing).
  const std::unique_ptr<int[]> neighbours(new int[static_cast<size_t>(start.back())]);
  for (size_t i = 0; i < triangles.size(); ++i)
  {
    if (i % reportEvery == 0)
    {
      progress.Report(0.1 + 0.1 * i / triangles.size());
    }
    const auto& t = triangles[i];
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      neighbours[static_cast<size_t>(fill[static_cast<size_t>(a)]++)] = b;
      neighbours[static_cast<size_t>(fill[static_cast<size_t>(b)]++)] = a;
    }
  }
  const auto vertex = [&points](int i)
  {
    return Eigen::Vector3d(points[3 * static_cast<size_t>(i)],
      points[3 * static_cast<size_t>(i) + 1], points[3 * static_cast<size_t>(i) + 2]);
  };
  std::vector<double> distance(static_cast<size_t>(n));
  const auto sweep = [&](int source, const Progress& sweepProgress)
  {
    size_t settled = 0;
    std::fill(distance.begin(), distance.end(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    distance[static_cast<size_t>(source)] = 0.0;
    queue.emplace(0.0, source);
    int farthest = source;
    while (!queue.empty())
    {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > distance[static_cast<size_t>(v)])
      {
        continue;
      }
      if (++settled % (size_t(1) << 16) == 0)
      {
        sweepProgress.Report(static_cast<double>(settled) / n);
      }
      if (d > distance[static_cast<size_t>(farthest)])
      {
        farthest = v;
      }
      const Eigen::Vector3d pv = vertex(v);
      for (int e = start[static_cast<size_t>(v)]; e < start[static_cast<size_t>(v) + 1]; ++e)
      {
        const int w = neighbours[static_cast<size_t>(e)];
        const double nd = d + (vertex(w) - pv).norm();
        if (nd < distance[static_cast<size_t>(w)])
        {
          distance[static_cast<size_t>(w)] = nd;
          queue.emplace(nd, w);
        }
      }
    }
    return farthest;
  };
  const int a = sweep(triangles[0][0], progress.Sub(0.2, 0.6));
  const int b = sweep(a, progress.Sub(0.6, 1.0));
  geodesicLength = distance[static_cast<size_t>(b)];
  for (int i = 0; i < n; ++i)
  {
    unreached += std::isinf(distance[static_cast<size_t>(i)]) && degree[static_cast<size_t>(i)] > 0;
  }
  return { a, b };
}

bool IsInsideMesh(const MeshSliceIndex& index, const Eigen::Vector3d& point)
{
  bool inside = false;
  for (int axis = 0; axis < 3; ++axis)
  {
    const Eigen::Vector3d normal = Eigen::Vector3d::Unit(axis);
    const PlaneCut cut = index.Cut(point, normal);
    int containing = 0;
    bool anyOpen = false;
    for (const ContourLoop& loop : cut.Loops)
    {
      if (!loop.Closed)
      {
        anyOpen = true;
      }
      else if (LoopContains(loop.Points, normal, point))
      {
        ++containing;
      }
    }
    inside = containing % 2 == 1;
    if (!anyOpen || inside)
    {
      return inside;
    }
  }
  return inside;
}

std::vector<SliceCentroid> AxisCentroids(const MeshSliceIndex& index,
  const CentroidOptions& options, CentroidReport& report, const Progress& progress)
{
  std::vector<SliceCentroid> result;
  const std::vector<double>& points = index.GetPoints();
  std::vector<Eigen::Vector3d> vertices;
  vertices.reserve(points.size() / 3);
  for (size_t i = 0; i + 2 < points.size(); i += 3)
  {
    vertices.emplace_back(points[i], points[i + 1], points[i + 2]);
  }
  if (vertices.empty())
  {
    return result;
  }
  Eigen::Vector3d mean;
  Eigen::Vector3d axis;
  PrincipalAxis(vertices, mean, axis);
  if ((options.Start && (*options.Start - mean).dot(axis) > 0.0) ||
    (!options.Start && options.End && (*options.End - mean).dot(axis) < 0.0))
  {
    axis = -axis;
  }
  double low = std::numeric_limits<double>::max();
  double high = -low;
  for (const auto& p : vertices)
  {
    const double t = (p - mean).dot(axis);
    low = std::min(low, t);
    high = std::max(high, t);
  }
  if (options.Start)
  {
    low = std::max(low, (*options.Start - mean).dot(axis));
  }
  if (options.End)
  {
    high = std::min(high, (*options.End - mean).dot(axis));
  }
  const int planes = options.NumberOfPlanes > 0
    ? options.NumberOfPlanes
    : std::max(1, static_cast<int>(std::floor((high - low) / options.Spacing)));
  if (options.Start)
  {
    SliceCentroid c;
    c.Point = *options.Start;
    c.Normal = axis;
    result.push_back(c);
  }
  for (int i = 0; i < planes; ++i)
  {
    progress.Report(static_cast<double>(i) / planes);
    const double t = low + (i + 0.5) * (high - low) / planes;
    const PlaneCut cut = index.Cut(mean + t * axis, axis);
    ++report.Planes;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    size_t count = 0;
    SliceCentroid c;
    c.Normal = axis;
    for (const ContourLoop& loop : cut.Loops)
    {
      for (const auto& p : loop.Points)
      {
        sum += p;
        ++count;
      }
      c.Area += loop.Closed ? loop.Area : 0.0;
      c.Perimeter += loop.Perimeter;
    }
    if (count == 0)
    {
      ++report.SkippedPlanes;
      continue;
    }
    c.Point = sum / static_cast<double>(count);
    c.EquivalentRadius = std::sqrt(c.Area / Pi);
    result.push_back(c);
  }
  progress.Report(1.0);
  if (options.End)
  {
    SliceCentroid c = result.empty() ? SliceCentroid{} : result.back();
    c.Point = *options.End;
    c.Normal = axis;
    result.push_back(c);
    report.ReachedEnd = true;
  }
  if (report.SkippedPlanes > 0)
  {
    report.Warnings.push_back(std::to_string(report.SkippedPlanes) + " of " +
      std::to_string(planes) + " axis planes missed the mesh");
  }
  return result;
}

namespace
{
/// Rotates unit `from` towards unit `to` by at most `maxAngle` (radians).
Eigen::Vector3d TurnTowards(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double maxAngle)
{
  const double angle = std::acos(std::clamp(from.dot(to), -1.0, 1.0));
  if (angle <= maxAngle)
  {
    return to;
  }
  Eigen::Vector3d axis = from.cross(to);
  if (axis.norm() < 1e-12)
  {
    return from;
  }
  return Eigen::AngleAxisd(maxAngle, axis.normalized()) * from;
}

/// The direction the wall runs through a loop: the eigenvector of the smallest eigenvalue of its
/// wall tensor, oriented along `along`. For a tube it is the axis; for a funnel too while its
/// half-angle is below about 25 degrees. False where it is not clear (a closed end's dome, whose
/// normals turn along the axis; a loop without wall).
bool WallAxis(const ContourLoop& loop, const Eigen::Vector3d& along, Eigen::Vector3d& axis)
{
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(loop.WallTensor);
  if (solver.info() != Eigen::Success || !(solver.eigenvalues()(1) > 0.0) ||
    solver.eigenvalues()(0) > 0.5 * solver.eigenvalues()(1))
  {
    return false;
  }
  axis = solver.eigenvectors().col(0).normalized();
  if (axis.dot(along) < 0.0)
  {
    axis = -axis;
  }
  return true;
}

/// Re-orients the plane through `o` to the direction the wall runs through `loop` (perpendicular to
/// the cut triangles' normals), within 20 degrees of the running direction `d`, and cuts again, up
/// to twice; `loop` becomes the last cut's loop. Returns the plane's normal.
Eigen::Vector3d ReorientToWall(const MeshSliceIndex& index, const Eigen::Vector3d& o,
  const Eigen::Vector3d& d, double ball, ContourLoop& loop, CentroidReport& report)
{
  Eigen::Vector3d n = d;
  for (int k = 0; k < 2; ++k)
  {
    Eigen::Vector3d w;
    if (!WallAxis(loop, n, w))
    {
      break;
    }
    w = TurnTowards(d, w, 0.35);
    if (w.dot(n) > std::cos(0.01))
    {
      break;
    }
    double b = ball;
    ContourLoop candidate;
    if (!ChooseLoop(
          index, o, w, b, 0.0, candidate, report.Planes, &loop.Triangles, &report.TracedPlanes))
    {
      break;
    }
    n = w;
    loop = std::move(candidate);
  }
  return n;
}

/// The running direction after the centroid `next` (of the plane with normal `n`): the normal
/// blended with the chord to a centroid about one radius back, turned at most step / radius from
/// the last direction `d`. A guessed march (`guessedLookBack` >= 0, how far back its chord
/// reaches) follows the chord alone, once it is longer than `minimumChord`.
Eigen::Vector3d NextDirection(const std::vector<SliceCentroid>& result, const SliceCentroid& next,
  const Eigen::Vector3d& n, const Eigen::Vector3d& d, double step, double radius,
  double guessedLookBack, double minimumChord)
{
  const bool guessed = guessedLookBack >= 0.0;
  const double lookBack = guessed ? guessedLookBack : std::max(next.EquivalentRadius, step);
  size_t back = result.size() - 1;
  double travelled = (next.Point - result[back].Point).norm();
  while (back > 0 && travelled < lookBack)
  {
    travelled += (result[back].Point - result[back - 1].Point).norm();
    --back;
  }
  Eigen::Vector3d target = n.dot(d) >= 0.0 ? n : Eigen::Vector3d(-n);
  const Eigen::Vector3d chord = next.Point - result[back].Point;
  if (guessed && chord.norm() > minimumChord)
  {
    target = chord.normalized();
  }
  else if (chord.norm() > 0.5 * step)
  {
    target = (target + chord.normalized()).normalized();
  }
  return guessed ? target : TurnTowards(d, target, std::min(0.5, step / radius));
}

/// Extends `result` (at least one centroid) plane by plane along the running direction `d`
/// until the lumen ends, the end point is near or MaximumNumberOfPlanes planes were cut.
/// In a wide, folded cavity (the stomach) the centroids of successive planes wobble, and a
/// direction taken from them alone swings back and forth. So each step is a fraction of the local
/// radius (never less than the spacing), each plane is re-oriented to the direction the wall runs
/// through its cut (within 20 degrees of the running direction), the direction turns at most as
/// fast as a centreline can bend in a lumen of that radius, and a centroid never goes back along
/// the running direction. With `guessed` the start direction is only a guess (the probe from a
/// surface vertex): the direction then follows the chord without the turn limit.
/// `seeds`: the triangles of the last centroid's loop, where the first plane's contour is traced
/// from (see ChooseLoop); each later plane's is traced from the loop before it.
void March(const MeshSliceIndex& index, std::vector<SliceCentroid>& result, Eigen::Vector3d d,
  const CentroidOptions& options, CentroidReport& report, const Progress& progress,
  std::vector<int> seeds, bool guessed = false)
{
  const double spacing = options.Spacing;
  double extent = std::max(result.back().Extent, spacing);
  double radius = result.back().EquivalentRadius > 0.0 ? result.back().EquivalentRadius : extent;
  const double distanceToEnd0 = options.End ? (*options.End - result.front().Point).norm() : 0.0;
  ContourLoop loop;
  int planes = 0;
  int stalled = 0;
  while (true)
  {
    const Eigen::Vector3d c = result.back().Point;
    if (!loop.Triangles.empty())
    {
      seeds = loop.Triangles;
    }
    double step = guessed ? spacing : std::max(spacing, 0.2 * radius);
    if (options.End)
    {
      const Eigen::Vector3d toEnd = *options.End - c;
      if (toEnd.dot(d) <= step && toEnd.norm() <= extent + step)
      {
        report.ReachedEnd = true;
        break;
      }
    }
    if (planes >= options.MaximumNumberOfPlanes)
    {
      report.Warnings.push_back("stopped after " + std::to_string(planes) +
        " planes (the maximum number of planes) at " + FormatPoint(c));
      break;
    }
    Eigen::Vector3d o = c + step * d;
    double ball = 2.0 * extent + 2.0 * step;
    if (!ChooseLoop(
          index, o, d, ball, extent + step, loop, report.Planes, &seeds, &report.TracedPlanes))
    {
      break; // the lumen ends here
    }
    // Where the lumen narrows (a funnel into the pylorus) the step shrinks with it.
    const double narrowStep = std::max(spacing, 0.2 * std::sqrt(loop.Area / Pi));
    if (!guessed && narrowStep < 0.7 * step)
    {
      step = narrowStep;
      o = c + step * d;
      ball = 2.0 * extent + 2.0 * step;
      if (!ChooseLoop(
            index, o, d, ball, extent + step, loop, report.Planes, &seeds, &report.TracedPlanes))
      {
        break;
      }
    }
    // A loop far smaller than the last (the plane grazing the wall where a funnel bends) is a
    // jump, not the lumen: back off the step, down to a quarter of the spacing, while it lasts.
    const double lastArea = result.back().Area;
    for (double shorter = 0.5 * step;
         !guessed && lastArea > 0.0 && loop.Area < 0.1 * lastArea && shorter >= 0.25 * spacing;
         shorter *= 0.5)
    {
      ContourLoop retry;
      double b = 2.0 * extent + 2.0 * shorter;
      if (!ChooseLoop(index, c + shorter * d, d, b, extent + shorter, retry, report.Planes, &seeds,
            &report.TracedPlanes))
      {
        break;
      }
      if (retry.Area > loop.Area)
      {
        step = shorter;
        o = c + step * d;
        ball = b;
        loop = std::move(retry);
      }
    }
    ++planes;
    Eigen::Vector3d n = d;
    if (!guessed && (o - result.front().Point).norm() > 2.0 * extent &&
      LoopContains(loop.Points, d, o))
    {
      n = ReorientToWall(index, o, d, ball, loop, report);
    }
    SliceCentroid next = MakeCentroid(loop, n);
    // A loop more than twice as wide as the last whose centroid lies well to the side of the
    // plane's origin: the plane takes in a cavity that opens beside the lumen (the fundus beside
    // the end of the oesophagus), and its centroid is off the lumen's line. The march goes on
    // from it (the next planes are the cavity's own), but it is not one of the path's centroids.
    // Never two in a row: the next plane's offset is measured from this one.
    if (!guessed && !result.back().OffLine && lastArea > 0.0 && loop.Area > 2.0 * lastArea)
    {
      const Eigen::Vector3d offset = next.Point - o;
      const double lateral = (offset - offset.dot(n) * n).norm();
      next.OffLine = lateral > std::max(step, 0.5 * result.back().EquivalentRadius);
    }
    // Never back along the running direction: a centroid behind the plane's origin moves up to
    // a quarter step ahead of the last one.
    const double advance = (next.Point - c).dot(d);
    if (!guessed && advance < 0.25 * step)
    {
      next.Point += (0.25 * step - advance) * d;
      ++stalled;
    }
    else
    {
      stalled = 0;
    }
    radius = std::max(next.EquivalentRadius, spacing);
    d = NextDirection(
      result, next, n, d, step, radius, guessed ? 0.5 * extent : -1.0, 1e-9 * index.GetDiagonal());
    extent = std::max(next.Extent, spacing);
    result.push_back(next);
    if (stalled >= 64)
    {
      report.Warnings.push_back("the march stalled at " + FormatPoint(result.back().Point) +
        " (64 planes in a row found no cross-section ahead of the last)");
      break;
    }
    if (options.End && distanceToEnd0 > 0.0)
    {
      progress.Report(1.0 - (*options.End - next.Point).norm() / distanceToEnd0);
    }
    else
    {
      progress.Report(static_cast<double>(planes) / options.MaximumNumberOfPlanes);
    }
  }
}
} // namespace

std::vector<SliceCentroid> AdaptiveCentroids(const MeshSliceIndex& index,
  const Eigen::Vector3d& start, const Eigen::Vector3d& direction, bool startIsCentroid,
  const CentroidOptions& options, CentroidReport& report, const Progress& progress)
{
  std::vector<SliceCentroid> result;
  const double spacing = options.Spacing;
  const double diagonal = index.GetDiagonal();
  Eigen::Vector3d d = direction.normalized();
  // A first guess for the search ball; ChooseLoop grows it while loops come back open.
  double extent = 4.0 * spacing;
  double ball = 4.0 * extent;
  ContourLoop loop;

  if (startIsCentroid)
  {
    SliceCentroid first;
    first.Point = start;
    first.Normal = d;
    first.Extent = extent;
    if (ChooseLoop(index, start, d, ball, 0.0, loop, report.Planes))
    {
      first = MakeCentroid(loop, d);
      first.Point = start;
    }
    result.push_back(first);
    March(index, result, d, options, report, progress, loop.Triangles);
  }
  else
  {
    // From a surface vertex: step in until a plane's closed loop contains its point.
    bool found = false;
    for (int k = 1; k * spacing <= 0.25 * diagonal && !found; ++k)
    {
      const Eigen::Vector3d o = start + k * spacing * d;
      ball = 4.0 * std::max(extent, k * spacing);
      if (ChooseLoop(index, o, d, ball, 0.0, loop, report.Planes))
      {
        result.push_back(MakeCentroid(loop, d));
        found = true;
      }
    }
    if (!found)
    {
      report.Warnings.push_back(
        "no closed cross-section found near the start " + FormatPoint(start));
      return result;
    }
    // The first planes are tilted (the direction was a guess). A few radii in they are
    // perpendicular; march back from there to where the lumen ends, and start from that end.
    CentroidOptions probe = options;
    probe.End.reset();
    probe.MaximumNumberOfPlanes = std::max(
      8, static_cast<int>(std::ceil(6.0 * std::max(result.back().Extent, spacing) / spacing)));
    // The probes report no progress of their own (the march from the lumen's end does), but
    // they are cancelled like it.
    const Progress probeProgress = progress.Sub(0.0, 0.0);
    CentroidReport scratch;
    March(index, result, d, probe, scratch, probeProgress, loop.Triangles, true);
    report.Planes += scratch.Planes;
    if (result.size() >= 3)
    {
      const Eigen::Vector3d dk =
        (result.back().Point - result[result.size() - 3].Point).normalized();
      std::vector<SliceCentroid> back{ result.back() };
      probe.MaximumNumberOfPlanes = options.MaximumNumberOfPlanes;
      CentroidReport backReport;
      March(index, back, -dk, probe, backReport, probeProgress, {}, true);
      report.Planes += backReport.Planes;
      const Eigen::Vector3d forward = back.size() >= 2
        ? Eigen::Vector3d((back[back.size() - 2].Point - back.back().Point).normalized())
        : dk;
      result.assign(1, back.back());
      result.back().Normal = forward;
      March(index, result, forward, options, report, progress, {});
    }
  }

  const auto offLine = std::remove_if(
    result.begin() + 1, result.end(), [](const SliceCentroid& c) { return c.OffLine; });
  report.OffLinePlanes = static_cast<int>(result.end() - offLine);
  result.erase(offLine, result.end());

  if (options.End)
  {
    if (!report.ReachedEnd)
    {
      std::ostringstream s;
      s.precision(3);
      s << "the lumen ended " << (*options.End - result.back().Point).norm()
        << " mm before the end point " << FormatPoint(*options.End);
      report.Warnings.push_back(s.str());
    }
    SliceCentroid last = result.back();
    last.Point = *options.End;
    result.push_back(last);
  }
  return result;
}

} // namespace path
} // namespace lumen
