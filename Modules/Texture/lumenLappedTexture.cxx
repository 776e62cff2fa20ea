#include "lumenLappedTexture.h"

#include "lumenError.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <string>

namespace lumen
{
namespace texture
{

Eigen::Matrix3d RotationAboutAxis(const Eigen::Vector3d& axis, double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d r;
  r << c + x * x * t, x * y * t - z * s, x * z * t + y * s, //
    y * x * t + z * s, c + y * y * t, y * z * t - x * s,    //
    z * x * t - y * s, z * y * t + x * s, c + z * z * t;
  return r;
}

Eigen::Vector3d UnfoldAcrossEdge(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, const Eigen::Vector3d& f)
{
  const Eigen::Vector3d edge = b - a;
  const double length = edge.norm();
  if (length == 0.0)
  {
    return f;
  }
  const Eigen::Vector3d u = edge / length;
  // The parts of c and f away from the edge line; f must end up opposite c.
  const Eigen::Vector3d wc = (c - a) - u * u.dot(c - a);
  const Eigen::Vector3d wf = (f - a) - u * u.dot(f - a);
  if (wc.squaredNorm() == 0.0 || wf.squaredNorm() == 0.0)
  {
    return f; // f (or c) on the edge line: every rotation about the edge leaves it there
  }
  // The angle between the two triangles' normals, signed about the edge direction.
  const Eigen::Vector3d target = -wc;
  const double angle = std::atan2(u.dot(wf.cross(target)), wf.dot(target));
  return a + RotationAboutAxis(u, angle) * (f - a);
}

bool TriangleStretch(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2, const Eigen::Vector2d& u0, const Eigen::Vector2d& u1,
  const Eigen::Vector2d& u2, double& s1, double& s2, double& det)
{
  const Eigen::Vector3d d1 = p1 - p0;
  const Eigen::Vector3d d2 = p2 - p0;
  const double x1 = d1.norm();
  const Eigen::Vector3d n = d1.cross(d2);
  const double twiceArea = n.norm();
  if (x1 == 0.0 || !(twiceArea > 1e-12 * std::max(x1 * x1, d2.squaredNorm())))
  {
    s1 = s2 = det = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  const Eigen::Vector3d e1 = d1 / x1;
  const Eigen::Vector3d e2 = (n / twiceArea).cross(e1);
  const double x2 = d2.dot(e1);
  const double y2 = d2.dot(e2);
  // J = U X^-1 with X = [x1 x2; 0 y2], U = [u1-u0, u2-u0].
  const Eigen::Vector2d c1 = (u1 - u0) / x1;
  const Eigen::Vector2d c2 = ((u2 - u0) - c1 * x2) / y2;
  const double a = c1.x(), b = c2.x(), c = c1.y(), d = c2.y();
  det = a * d - b * c;
  // Singular values of a 2 x 2 matrix without the cancellation of the eigenvalue formula.
  const double q = std::hypot(a + d, c - b);
  const double r = std::hypot(a - d, c + b);
  s1 = 0.5 * (q + r);
  s2 = 0.5 * std::abs(q - r);
  return true;
}

double LappedTextureResult::Coverage() const
{
  const size_t n = this->PatchOfTriangle.size();
  return n == 0 ? 1.0 : static_cast<double>(this->CoveredTriangles) / static_cast<double>(n);
}

namespace
{

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

double Cross2(const Vec2& a, const Vec2& b)
{
  return a.x() * b.y() - a.y() * b.x();
}

// Whether two triangles' interiors overlap (separating axis test, touching allowed).
bool TrianglesOverlap(const Vec2* p, const Vec2* q, double tolerance)
{
  for (int pass = 0; pass < 2; ++pass)
  {
    const Vec2* t = pass == 0 ? p : q;
    for (int k = 0; k < 3; ++k)
    {
      const Vec2 e = t[(k + 1) % 3] - t[k];
      const double length = e.norm();
      if (length == 0.0)
      {
        continue;
      }
      const Vec2 normal(-e.y() / length, e.x() / length);
      double minP = std::numeric_limits<double>::max(), maxP = -minP;
      double minQ = minP, maxQ = -minP;
      for (int i = 0; i < 3; ++i)
      {
        const double a = normal.dot(p[i]);
        const double b = normal.dot(q[i]);
        minP = std::min(minP, a);
        maxP = std::max(maxP, a);
        minQ = std::min(minQ, b);
        maxQ = std::max(maxQ, b);
      }
      if (maxP <= minQ + tolerance || maxQ <= minP + tolerance)
      {
        return false;
      }
    }
  }
  return true;
}

// A uniform grid over the patch's square [-R, R]^2 (around its centre) of the patch's
// triangles, for the overlap test. Cleared cell by cell between patches.
class PatchGrid
{
public:
  void Reset(const Vec2& centre, double radius, double cell)
  {
    for (int c : this->Touched)
    {
      this->Cells[c].clear();
    }
    this->Touched.clear();
    this->Triangles.clear();
    this->Size = std::max(1, std::min(128, static_cast<int>(std::ceil(2.0 * radius / cell))));
    this->Origin = centre - Vec2(radius, radius);
    this->InvCell = this->Size / (2.0 * radius);
    if (this->Cells.size() < static_cast<size_t>(this->Size * this->Size))
    {
      this->Cells.resize(this->Size * this->Size);
    }
  }
  bool Overlaps(const Vec2* t, double tolerance) const
  {
    int lo[2], hi[2];
    this->Range(t, lo, hi);
    for (int y = lo[1]; y <= hi[1]; ++y)
    {
      for (int x = lo[0]; x <= hi[0]; ++x)
      {
        for (int i : this->Cells[y * this->Size + x])
        {
          if (TrianglesOverlap(t, this->Triangles[i].data(), tolerance))
          {
            return true;
          }
        }
      }
    }
    return false;
  }
  void Add(const Vec2* t)
  {
    const int index = static_cast<int>(this->Triangles.size());
    this->Triangles.push_back({ t[0], t[1], t[2] });
    int lo[2], hi[2];
    this->Range(t, lo, hi);
    for (int y = lo[1]; y <= hi[1]; ++y)
    {
      for (int x = lo[0]; x <= hi[0]; ++x)
      {
        auto& cell = this->Cells[y * this->Size + x];
        if (cell.empty())
        {
          this->Touched.push_back(y * this->Size + x);
        }
        cell.push_back(index);
      }
    }
  }

private:
  void Range(const Vec2* t, int* lo, int* hi) const
  {
    for (int d = 0; d < 2; ++d)
    {
      const double a = std::min({ t[0][d], t[1][d], t[2][d] });
      const double b = std::max({ t[0][d], t[1][d], t[2][d] });
      lo[d] = std::clamp(
        static_cast<int>(std::floor((a - this->Origin[d]) * this->InvCell)), 0, this->Size - 1);
      hi[d] = std::clamp(
        static_cast<int>(std::floor((b - this->Origin[d]) * this->InvCell)), 0, this->Size - 1);
    }
  }

  std::vector<std::vector<int>> Cells;
  std::vector<int> Touched;
  std::vector<std::array<Vec2, 3>> Triangles;
  int Size = 1;
  Vec2 Origin = Vec2::Zero();
  double InvCell = 1.0;
};

DistortionStats Summarise(std::vector<double>& area, std::vector<double>& angle)
{
  DistortionStats s;
  if (area.empty())
  {
    return s;
  }
  auto meanP95 = [](std::vector<double>& v, double& mean, double& p95)
  {
    double sum = 0.0;
    for (double x : v)
    {
      sum += x;
    }
    mean = sum / static_cast<double>(v.size());
    const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(0.95 * v.size())) - 1);
    std::nth_element(v.begin(), v.begin() + k, v.end());
    p95 = v[k];
  };
  meanP95(area, s.AreaMean, s.AreaP95);
  meanP95(angle, s.AngleMean, s.AngleP95);
  return s;
}

void CheckParameters(const LappedTextureParameters& p)
{
  if (!(p.PatchSize > 0.0) || !std::isfinite(p.PatchSize))
  {
    throw lumen::ParameterError("patch size must be a positive number of mm");
  }
  if (!(p.TexelsPerMm > 0.0) || !std::isfinite(p.TexelsPerMm))
  {
    throw lumen::ParameterError("texels per mm must be positive");
  }
  if (p.TextureWidth < 1 || p.TextureHeight < 1)
  {
    throw lumen::ParameterError("texture size must be at least 1 x 1 texels");
  }
  if (!(p.MaxStretch >= 1.0) || !std::isfinite(p.MaxStretch))
  {
    throw lumen::ParameterError("maximum stretch must be a number >= 1");
  }
}

} // namespace

LappedTextureResult ComputeLappedTexture(const double* points, const TriangleMesh& mesh,
  const DualGraph& graph, const LappedTextureParameters& parameters, const Progress& progress)
{
  CheckParameters(parameters);
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType np = mesh.NumberOfPoints;
  const vtkIdType* conn = mesh.Connectivity;
  if (static_cast<vtkIdType>(graph.EdgeNeighbor.size()) != 3 * nt)
  {
    throw lumen::Error("lapped texture: the dual graph does not belong to this mesh");
  }
  LappedTextureResult result;
  result.PatchOfTriangle.assign(nt, -1);
  result.CornerPoint.assign(3 * nt, -1);
  result.AreaDistortion.assign(nt, std::numeric_limits<float>::quiet_NaN());
  result.AngleDistortion.assign(nt, std::numeric_limits<float>::quiet_NaN());
  result.PointSource.reserve(np + np / 4);
  result.PointTCoords.reserve(np + np / 4);
  result.PointPlane.reserve(np + np / 4);
  if (nt == 0)
  {
    return result;
  }
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };

  // Per vertex: the patch it was last placed in, its output point and its place in the plane.
  std::vector<vtkIdType> placedIn(np, -1);
  std::vector<vtkIdType> placedPoint(np, -1);
  std::vector<Vec2> placedUV(np);
  std::vector<signed char> orientation(nt, 0);
  std::vector<signed char> degenerate(nt, 0);

  double edgeSum = 0.0;
  vtkIdType edgeCount = 0;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const vtkIdType* c = conn + 3 * t;
    const Vec3 p0 = P(c[0]), p1 = P(c[1]), p2 = P(c[2]);
    const double longest =
      std::max({ (p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm() });
    const double twiceArea = (p1 - p0).cross(p2 - p0).norm();
    degenerate[t] =
      (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] || !(twiceArea > 1e-12 * longest));
    if (t % 16 == 0)
    {
      edgeSum += std::sqrt(longest);
      ++edgeCount;
    }
  }
  const double meanEdge = edgeSum / std::max<vtkIdType>(1, edgeCount);
  const double radius = 0.5 * parameters.PatchSize;
  const double cellSize = std::max(2.0 * meanEdge, 2.0 * radius / 128.0);
  const double tolerance = 1e-9 * std::max(radius, meanEdge);
  const double maxStretch = parameters.MaxStretch;
  const double texScaleU = parameters.TexelsPerMm / parameters.TextureWidth;
  const double texScaleV = parameters.TexelsPerMm / parameters.TextureHeight;

  std::mt19937 random(parameters.Seed);
  std::uniform_real_distribution<double> angleDistribution(0.0, 2.0 * M_PI);
  PatchGrid grid;
  std::deque<vtkIdType> seeds;                // breadth-first seeds: triangles a patch stopped at
  std::deque<std::array<vtkIdType, 2>> front; // (triangle, parent half-edge 3 parent + k)
  std::vector<vtkIdType> patchTriangles;
  std::vector<vtkIdType> patchPoints;
  vtkIdType nextUnvisited = 0;
  vtkIdType done = 0;
  vtkIdType reported = 0;

  auto place = [&](vtkIdType v, vtkIdType patch, const Vec2& uv)
  {
    placedIn[v] = patch;
    placedUV[v] = uv;
    placedPoint[v] = static_cast<vtkIdType>(result.PointSource.size());
    result.PointSource.push_back(v);
    result.PointTCoords.push_back({ 0.0f, 0.0f });
    result.PointPlane.push_back({ uv.x(), uv.y() });
    patchPoints.push_back(placedPoint[v]);
  };
  auto accept = [&](vtkIdType t, vtkIdType patch, signed char orient)
  {
    result.PatchOfTriangle[t] = patch;
    orientation[t] = orient;
    const vtkIdType* c = conn + 3 * t;
    for (int k = 0; k < 3; ++k)
    {
      result.CornerPoint[3 * t + k] = placedPoint[c[k]];
      const vtkIdType n = graph.EdgeNeighbor[3 * t + k];
      if (n >= 0 && result.PatchOfTriangle[n] < 0 && !degenerate[n])
      {
        front.push_back({ n, 3 * t + k });
      }
    }
    patchTriangles.push_back(t);
    ++done;
  };

  while (true)
  {
    // The next seed: the first still uncovered triangle a previous patch stopped at (so
    // neighbouring patches line up), or the next uncovered triangle (another component).
    vtkIdType seed = -1;
    while (!seeds.empty() && seed < 0)
    {
      const vtkIdType s = seeds.front();
      seeds.pop_front();
      if (result.PatchOfTriangle[s] < 0 && !degenerate[s])
      {
        seed = s;
      }
    }
    while (seed < 0 && nextUnvisited < nt)
    {
      if (result.PatchOfTriangle[nextUnvisited] < 0 && !degenerate[nextUnvisited])
      {
        seed = nextUnvisited;
      }
      ++nextUnvisited;
    }
    if (seed < 0)
    {
      break;
    }
    const vtkIdType patch = static_cast<vtkIdType>(result.Patches.size());
    patchTriangles.clear();
    patchPoints.clear();

    // The seed triangle in its own plane: a at the origin, b on the x axis, c above it.
    const vtkIdType* sc = conn + 3 * seed;
    {
      const Vec3 a = P(sc[0]), b = P(sc[1]), c = P(sc[2]);
      const Vec3 e1 = (b - a).normalized();
      const Vec3 e2 = (b - a).cross(c - a).normalized().cross(e1);
      const Vec2 ua(0.0, 0.0), ub((b - a).norm(), 0.0), uc((c - a).dot(e1), (c - a).dot(e2));
      const Vec2 centre = (ua + ub + uc) / 3.0;
      place(sc[0], patch, ua - centre);
      place(sc[1], patch, ub - centre);
      place(sc[2], patch, uc - centre);
      grid.Reset(Vec2::Zero(), radius, cellSize);
      const Vec2 tri[3] = { placedUV[sc[0]], placedUV[sc[1]], placedUV[sc[2]] };
      grid.Add(tri);
      accept(seed, patch, 1);
    }

    while (!front.empty())
    {
      const auto [t, parentEdge] = front.front();
      front.pop_front();
      if (result.PatchOfTriangle[t] >= 0)
      {
        continue;
      }
      const vtkIdType parent = parentEdge / 3;
      const int k = static_cast<int>(parentEdge % 3);
      const vtkIdType* pc = conn + 3 * parent;
      const vtkIdType va = pc[k], vb = pc[(k + 1) % 3], vc = pc[(k + 2) % 3];
      const vtkIdType* tc = conn + 3 * t;
      int freeCorner = 0;
      while (tc[freeCorner] == va || tc[freeCorner] == vb)
      {
        ++freeCorner;
      }
      const vtkIdType vf = tc[freeCorner];
      // The child's winding agrees with the parent's when it runs the shared edge b -> a, that
      // is when its corners go f, b, a.
      const bool sameWinding = tc[(freeCorner + 1) % 3] == vb;
      const signed char orient =
        static_cast<signed char>(sameWinding ? orientation[parent] : -orientation[parent]);

      Vec2 uf;
      const bool isNew = placedIn[vf] != patch;
      if (isNew)
      {
        // Rotate the free vertex into the parent's plane (§4.2), then carry it into the patch
        // plane with the parent's own map (barycentric extension).
        const Vec3 a = P(va), b = P(vb), c = P(vc);
        const Vec3 f = UnfoldAcrossEdge(a, b, c, P(vf));
        const Vec3 e1 = (b - a).normalized();
        const Vec3 e2 = (b - a).cross(c - a).normalized().cross(e1);
        const double length = (b - a).norm();
        const double xc = (c - a).dot(e1), yc = (c - a).dot(e2);
        const double xf = (f - a).dot(e1), yf = (f - a).dot(e2);
        const double beta = yf / yc;
        const double alpha = (xf - beta * xc) / length;
        const Vec2& ua = placedUV[va];
        uf = ua + alpha * (placedUV[vb] - ua) + beta * (placedUV[vc] - ua);
        if (uf.squaredNorm() > radius * radius)
        {
          seeds.push_back(t);
          continue; // the patch size
        }
      }
      else
      {
        uf = placedUV[vf];
      }
      // Fold: the free vertex must land across the shared edge from the parent's third vertex.
      const Vec2& ua = placedUV[va];
      const Vec2& ub = placedUV[vb];
      const double sideC = Cross2(ub - ua, placedUV[vc] - ua);
      const double sideF = Cross2(ub - ua, uf - ua);
      bool ok = sideC * sideF < 0.0;
      if (ok)
      {
        Vec2 corner[3];
        for (int i = 0; i < 3; ++i)
        {
          corner[i] = tc[i] == vf ? uf : placedUV[tc[i]];
        }
        double s1, s2, det;
        TriangleStretch(P(tc[0]), P(tc[1]), P(tc[2]), corner[0], corner[1], corner[2], s1, s2, det);
        ok = det * orient > 0.0 && s1 <= maxStretch && s2 * maxStretch >= 1.0;
        if (ok && parameters.CheckOverlap)
        {
          ok = !grid.Overlaps(corner, tolerance);
        }
        if (ok)
        {
          grid.Add(corner);
        }
      }
      if (!ok)
      {
        seeds.push_back(t);
        continue; // overlap or stretch
      }
      if (isNew)
      {
        place(vf, patch, uf);
      }
      accept(t, patch, orient);
    }

    // Into the texture square: centred, at texels per mm, randomly rotated.
    const double angle = parameters.RandomRotation ? angleDistribution(random) : 0.0;
    const double ca = std::cos(angle), sa = std::sin(angle);
    for (vtkIdType point : patchPoints)
    {
      const Vec2 uv(result.PointPlane[point][0], result.PointPlane[point][1]);
      result.PointTCoords[point] = { static_cast<float>(
                                       0.5 + texScaleU * (ca * uv.x() - sa * uv.y())),
        static_cast<float>(0.5 + texScaleV * (sa * uv.x() + ca * uv.y())) };
    }
    PatchInfo info;
    info.Seed = seed;
    info.NumberOfTriangles = static_cast<vtkIdType>(patchTriangles.size());
    result.Patches.push_back(info);
    if (done - reported > nt / 100)
    {
      reported = done;
      progress.Report(static_cast<double>(done) / static_cast<double>(nt));
    }
  }

  // Degenerate triangles: a patch each, laid along their longest edge (zero area in the plane).
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (!degenerate[t])
    {
      continue;
    }
    const vtkIdType patch = static_cast<vtkIdType>(result.Patches.size());
    const vtkIdType* c = conn + 3 * t;
    Vec3 direction = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 d = P(c[(k + 1) % 3]) - P(c[k]);
      if (d.squaredNorm() > direction.squaredNorm())
      {
        direction = d;
      }
    }
    if (direction.squaredNorm() > 0.0)
    {
      direction.normalize();
    }
    patchPoints.clear();
    const Vec3 origin = P(c[0]);
    for (int k = 0; k < 3; ++k)
    {
      if (placedIn[c[k]] != patch)
      {
        place(c[k], patch, Vec2(direction.dot(P(c[k]) - origin), 0.0));
      }
      result.CornerPoint[3 * t + k] = placedPoint[c[k]];
    }
    for (vtkIdType point : patchPoints)
    {
      result.PointTCoords[point] = {
        static_cast<float>(0.5 + texScaleU * result.PointPlane[point][0]), 0.5f
      };
    }
    result.PatchOfTriangle[t] = patch;
    PatchInfo info;
    info.Seed = t;
    info.NumberOfTriangles = 1;
    result.Patches.push_back(info);
    ++result.DegenerateTriangles;
  }

  // Metrics, measured on the output coordinates (in mm of the patch plane).
  std::vector<std::vector<vtkIdType>> trianglesOfPatch(result.Patches.size());
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const vtkIdType patch = result.PatchOfTriangle[t];
    if (patch < 0)
    {
      continue;
    }
    bool finite = true;
    Vec2 uv[3];
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType point = result.CornerPoint[3 * t + k];
      finite = finite && point >= 0 && std::isfinite(result.PointTCoords[point][0]) &&
        std::isfinite(result.PointTCoords[point][1]);
      if (point >= 0)
      {
        uv[k] = Vec2(result.PointPlane[point][0], result.PointPlane[point][1]);
      }
    }
    if (!finite)
    {
      continue;
    }
    ++result.CoveredTriangles;
    trianglesOfPatch[patch].push_back(t);
    if (degenerate[t])
    {
      continue;
    }
    const vtkIdType* c = conn + 3 * t;
    double s1, s2, det;
    TriangleStretch(P(c[0]), P(c[1]), P(c[2]), uv[0], uv[1], uv[2], s1, s2, det);
    result.FlippedTriangles += det * orientation[t] <= 0.0 ? 1 : 0;
    result.AreaDistortion[t] = static_cast<float>(std::abs(s1 * s2 - 1.0));
    result.AngleDistortion[t] = static_cast<float>(s2 > 0.0 ? s1 / s2 - 1.0 : HUGE_VAL);
  }
  std::vector<double> area, angle, allArea, allAngle;
  allArea.reserve(nt);
  allAngle.reserve(nt);
  for (size_t patch = 0; patch < result.Patches.size(); ++patch)
  {
    area.clear();
    angle.clear();
    double surface = 0.0;
    for (vtkIdType t : trianglesOfPatch[patch])
    {
      const vtkIdType* c = conn + 3 * t;
      surface += 0.5 * (P(c[1]) - P(c[0])).cross(P(c[2]) - P(c[0])).norm();
      if (!degenerate[t])
      {
        area.push_back(result.AreaDistortion[t]);
        angle.push_back(result.AngleDistortion[t]);
      }
    }
    allArea.insert(allArea.end(), area.begin(), area.end());
    allAngle.insert(allAngle.end(), angle.begin(), angle.end());
    result.Patches[patch].Area = surface;
    result.Patches[patch].Distortion = Summarise(area, angle);
  }
  result.Distortion = Summarise(allArea, allAngle);
  progress.Report(1.0);
  return result;
}

} // namespace texture
} // namespace lumen
