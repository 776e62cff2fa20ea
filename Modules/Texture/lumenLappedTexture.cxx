#include "lumenLappedTexture.h"

#include "lumenError.h"
#include "lumenTwoHalves.h"

#include <vtkSMPTools.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>

// The growth's small steps, inlined into it: called, they pass their vectors through memory
// (a tenth of the mapping's time on the 4M-triangle tube).
#if defined(__GNUC__)
#define LUMEN_HOT_INLINE [[gnu::always_inline]] inline
#define LUMEN_HOT_LAMBDA __attribute__((always_inline))
#else
#define LUMEN_HOT_INLINE inline
#define LUMEN_HOT_LAMBDA
#endif

namespace lumen
{
namespace texture
{

using mesh::DualGraph;
using mesh::MaxDualGraphIndex;
using mesh::TriangleMesh;
using mesh::detail::TwoHalves;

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

namespace
{

/// Loops shorter than this run both halves on the calling thread.
constexpr vtkIdType TwoHalvesMinimum = 8192;

// The stretch of a triangle given in its own orthonormal frame: p0 at the origin, p1 at
// (x1, 0), p2 at (x2, y2) with y2 >= 0, so that twiceArea = x1 y2 and |p2 - p0|^2 = d2Squared.
// invX1 and invY2 are 1 / x1 and 1 / y2 (the callers have them, or make them early, so that no
// division waits at the end of the chain).
LUMEN_HOT_INLINE bool StretchInFrame(double x1, double x2, double y2, double d2Squared,
  double invX1, double invY2, const Eigen::Vector2d& u0, const Eigen::Vector2d& u1,
  const Eigen::Vector2d& u2, double& s1, double& s2, double& det, double& twiceArea)
{
  twiceArea = x1 * y2;
  if (x1 == 0.0 || !(twiceArea > 1e-12 * std::max(x1 * x1, d2Squared)))
  {
    s1 = s2 = det = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  // J = U X^-1 with X = [x1 x2; 0 y2], U = [u1-u0, u2-u0].
  const Eigen::Vector2d c1 = (u1 - u0) * invX1;
  const Eigen::Vector2d c2 = ((u2 - u0) - c1 * x2) * invY2;
  const double a = c1.x(), b = c2.x(), c = c1.y(), d = c2.y();
  det = a * d - b * c;
  // Singular values of a 2 x 2 matrix without the cancellation of the eigenvalue formula.
  const double q = std::sqrt((a + d) * (a + d) + (c - b) * (c - b));
  const double r = std::sqrt((a - d) * (a - d) + (c + b) * (c + b));
  s1 = 0.5 * (q + r);
  s2 = 0.5 * std::abs(q - r);
  return true;
}

// TriangleStretch, also giving twice the 3D triangle's area (the mapping needs both).
LUMEN_HOT_INLINE bool Stretch(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2, const Eigen::Vector2d& u0, const Eigen::Vector2d& u1,
  const Eigen::Vector2d& u2, double& s1, double& s2, double& det, double& twiceArea)
{
  const Eigen::Vector3d d1 = p1 - p0;
  const Eigen::Vector3d d2 = p2 - p0;
  const double x1 = d1.norm();
  // d2 in the orthonormal frame (e1 along d1, e2 in the plane towards d2): x2 = d2 . e1 and
  // y2 = |d1 x d2| / |d1|, without building e2.
  const double cross = d1.cross(d2).norm();
  const double invX1 = x1 > 0.0 ? 1.0 / x1 : 0.0;
  return StretchInFrame(x1, d1.dot(d2) * invX1, cross * invX1, d2.squaredNorm(), invX1, x1 / cross,
    u0, u1, u2, s1, s2, det, twiceArea);
}

} // namespace

bool TriangleStretch(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2, const Eigen::Vector2d& u0, const Eigen::Vector2d& u1,
  const Eigen::Vector2d& u2, double& s1, double& s2, double& det)
{
  double twiceArea;
  return Stretch(p0, p1, p2, u0, u1, u2, s1, s2, det, twiceArea);
}

namespace
{
void CheckRange(double value, double low, double high, const char* name, const char* unit)
{
  if (!(value >= low && value <= high))
  {
    std::ostringstream message;
    message << name << ": " << value << unit << " is outside [" << low << ", " << high << "]";
    throw lumen::ParameterError(message.str());
  }
}
} // namespace

void LappedTextureParameters::Validate() const
{
  CheckRange(this->PatchSize, MinimumPatchSize, MaximumPatchSize, "patch_size", " mm");
  CheckRange(this->TexelsPerMm, MinimumTexelsPerMm, MaximumTexelsPerMm, "texels_per_mm", "");
  CheckRange(this->TextureWidth, MinimumTextureSize, MaximumTextureSize, "texture_width", "");
  CheckRange(this->TextureHeight, MinimumTextureSize, MaximumTextureSize, "texture_height", "");
  CheckRange(this->MaxStretch, MinimumMaxStretch, MaximumMaxStretch, "max_stretch", "");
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

// One breadth-first step across the parent's edge `parentEdge` (3 * parent + corner) into
// triangle t: the shared edge (a, b), the parent's third corner c, the child's free corner f,
// and whether the child's winding agrees with the parent's (it runs the shared edge b -> a,
// that is its corners go f, b, a).
struct EdgeStep
{
  vtkIdType A, B, C, F;
  int FreeCorner; // the child's corner holding F
  bool SameWinding;
};

LUMEN_HOT_INLINE EdgeStep StepAcross(const vtkIdType* conn, vtkIdType t, vtkIdType parentEdge)
{
  const vtkIdType parent = parentEdge / 3;
  const int k = static_cast<int>(parentEdge % 3);
  const vtkIdType* pc = conn + 3 * parent;
  EdgeStep step{ pc[k], pc[(k + 1) % 3], pc[(k + 2) % 3], 0, 0, false };
  const vtkIdType* tc = conn + 3 * t;
  int freeCorner = 0;
  while (tc[freeCorner] == step.A || tc[freeCorner] == step.B)
  {
    ++freeCorner;
  }
  step.F = tc[freeCorner];
  step.FreeCorner = freeCorner;
  step.SameWinding = tc[(freeCorner + 1) % 3] == step.B;
  return step;
}

// The free vertex f of the triangle across edge (a, b) from the placed triangle (a, b, c),
// rotated about the shared edge into the placed triangle's plane, opposite c (UnfoldAcrossEdge,
// report section 4.2): a rotation about the edge keeps the coordinate along the edge and the
// distance from it, so in the edge's frame (x along a -> b, y towards c) f lands at
// (xf, -|f - a|_perp). Then carried into the patch plane with the placed triangle's own map
// (barycentric extension of ua, ub, uc). `child` gets the child triangle (a, b, f) in its own
// frame (|b - a|, xf, |yf|, |f - a|^2), for measuring it without going back to 3D.
struct ChildFrame
{
  double X1, X2, Y2, D2Squared, InvX1, InvY2;
};

LUMEN_HOT_INLINE Vec2 UnfoldedUV(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& f,
  const Vec2& ua, const Vec2& ub, const Vec2& uc, ChildFrame& child)
{
  const Vec3 ab = b - a, ac = c - a, af = f - a;
  const double length = ab.norm();
  const double inverse = 1.0 / length;
  const Vec3 u = ab * inverse;
  const double xc = ac.dot(u), xf = af.dot(u);
  // The distances from the edge line are |ab x ac| / |ab| and |ab x af| / |ab| (no
  // cancellation for thin triangles), and beta is minus their ratio.
  const double crossC = ab.cross(ac).norm(), crossF = ab.cross(af).norm();
  child = { length, xf, crossF * inverse, af.squaredNorm(), inverse, length / crossF };
  const double beta = -crossF / crossC;
  const double alpha = (xf - beta * xc) * inverse;
  return ua + alpha * (ub - ua) + beta * (uc - ua);
}

// A triangle in the patch plane with what the overlap test needs: corners, unit edge normals
// (zero-length edges marked) and bounding box.
struct PlaneTriangle
{
  Vec2 P[3];
  Vec2 N[3];
  bool Valid[3];
  double Lo[2], Hi[2];

  explicit PlaneTriangle(const Vec2* t)
  {
    for (int k = 0; k < 3; ++k)
    {
      this->P[k] = t[k];
      const Vec2 e = t[k == 2 ? 0 : k + 1] - t[k];
      const double length = e.norm();
      this->Valid[k] = length > 0.0;
      this->N[k] = this->Valid[k] ? Vec2(-e.y() / length, e.x() / length) : Vec2::Zero();
    }
    for (int d = 0; d < 2; ++d)
    {
      this->Lo[d] = std::min({ t[0][d], t[1][d], t[2][d] });
      this->Hi[d] = std::max({ t[0][d], t[1][d], t[2][d] });
    }
  }
};

// Whether two triangles' interiors overlap (separating axis test over the six edge normals,
// touching within `tolerance` allowed). The bounding boxes are tried first: an axis-aligned
// separation implies one along an edge normal (the least penetration of two convex polygons is
// along one of their edge normals), so the answer is the same, only cheaper.
bool TrianglesOverlap(const PlaneTriangle& p, const PlaneTriangle& q, double tolerance)
{
  for (int d = 0; d < 2; ++d)
  {
    if (p.Hi[d] <= q.Lo[d] + tolerance || q.Hi[d] <= p.Lo[d] + tolerance)
    {
      return false;
    }
  }
  for (int pass = 0; pass < 2; ++pass)
  {
    const PlaneTriangle& t = pass == 0 ? p : q;
    for (int k = 0; k < 3; ++k)
    {
      if (!t.Valid[k])
      {
        continue;
      }
      const Vec2& n = t.N[k];
      const double a0 = n.dot(p.P[0]), a1 = n.dot(p.P[1]), a2 = n.dot(p.P[2]);
      const double b0 = n.dot(q.P[0]), b1 = n.dot(q.P[1]), b2 = n.dot(q.P[2]);
      const double minP = std::min({ a0, a1, a2 }), maxP = std::max({ a0, a1, a2 });
      const double minQ = std::min({ b0, b1, b2 }), maxQ = std::max({ b0, b1, b2 });
      if (maxP <= minQ + tolerance || maxQ <= minP + tolerance)
      {
        return false;
      }
    }
  }
  return true;
}

// A uniform grid of linked lists over a square in the patch plane, for the overlap tests: per
// cell the head of a list of nodes, each an item and the next node. Reset clears only the cells
// the last use filled.
class CellLists
{
public:
  struct Node
  {
    int Item;
    int Next;
  };

  /// The square [origin, origin + side]^2 in cells about `cell` wide (at most 256 a side).
  void Reset(const Vec2& origin, double side, double cell)
  {
    for (int c : this->Touched)
    {
      this->Heads[c] = -1;
    }
    this->Touched.clear();
    this->Nodes.clear();
    this->Size = std::max(1, std::min(256, static_cast<int>(std::ceil(side / cell))));
    this->Origin = origin;
    this->InvCell = this->Size / side;
    if (this->Heads.size() < static_cast<size_t>(this->Size * this->Size))
    {
      this->Heads.resize(this->Size * this->Size, -1);
    }
  }

  /// The cells [lo, hi] (clamped to the grid) under the box [boxLo, boxHi].
  void Range(const double* boxLo, const double* boxHi, int* lo, int* hi) const
  {
    for (int d = 0; d < 2; ++d)
    {
      lo[d] = this->Index((boxLo[d] - this->Origin[d]) * this->InvCell);
      hi[d] = this->Index((boxHi[d] - this->Origin[d]) * this->InvCell);
    }
  }

  int Cell(int x, int y) const { return y * this->Size + x; }
  void Push(int cell, int item)
  {
    if (this->Heads[cell] < 0)
    {
      this->Touched.push_back(cell);
    }
    this->Nodes.push_back({ item, this->Heads[cell] });
    this->Heads[cell] = static_cast<int>(this->Nodes.size()) - 1;
  }
  int& Head(int cell) { return this->Heads[cell]; }
  Node& At(int node) { return this->Nodes[node]; }

  size_t GetMemorySize() const
  {
    return (this->Heads.capacity() + this->Touched.capacity()) * sizeof(int) +
      this->Nodes.capacity() * sizeof(Node);
  }

private:
  // Clamped before the conversion (truncation is then the floor); NaN goes to cell 0.
  int Index(double v) const
  {
    return v >= 0.0 ? (v < this->Size ? static_cast<int>(v) : this->Size - 1) : 0;
  }

  std::vector<int> Heads;
  std::vector<int> Touched;
  std::vector<Node> Nodes;
  int Size = 1;
  Vec2 Origin = Vec2::Zero();
  double InvCell = 1.0;
};

// A uniform grid over the patch's square [-R, R]^2 (around its centre) of the patch's
// triangles, for the splotch growth's overlap test (a splotch starts from a whole base patch):
// per cell a linked list of entries, each triangle tested once per query (stamped). Reset
// touches only the cells used by the last patch.
class PatchGrid
{
public:
  void Reset(const Vec2& centre, double radius, double cell)
  {
    this->Cells.Reset(centre - Vec2(radius, radius), 2.0 * radius, cell);
    this->Triangles.clear();
    this->Stamp.clear();
  }
  bool Overlaps(const PlaneTriangle& t, double tolerance)
  {
    ++this->Query;
    int lo[2], hi[2];
    this->Cells.Range(t.Lo, t.Hi, lo, hi);
    for (int y = lo[1]; y <= hi[1]; ++y)
    {
      for (int x = lo[0]; x <= hi[0]; ++x)
      {
        for (int e = this->Cells.Head(this->Cells.Cell(x, y)); e >= 0; e = this->Cells.At(e).Next)
        {
          const int i = this->Cells.At(e).Item;
          if (this->Stamp[i] == this->Query)
          {
            continue;
          }
          this->Stamp[i] = this->Query;
          if (TrianglesOverlap(t, this->Triangles[i], tolerance))
          {
            return true;
          }
        }
      }
    }
    return false;
  }
  void Add(const PlaneTriangle& t)
  {
    const int index = static_cast<int>(this->Triangles.size());
    this->Triangles.push_back(t);
    this->Stamp.push_back(0);
    int lo[2], hi[2];
    this->Cells.Range(t.Lo, t.Hi, lo, hi);
    for (int y = lo[1]; y <= hi[1]; ++y)
    {
      for (int x = lo[0]; x <= hi[0]; ++x)
      {
        this->Cells.Push(this->Cells.Cell(x, y), index);
      }
    }
  }

  size_t GetMemorySize() const
  {
    return this->Cells.GetMemorySize() + this->Triangles.capacity() * sizeof(PlaneTriangle) +
      this->Stamp.capacity() * sizeof(std::uint64_t);
  }

private:
  CellLists Cells;
  std::vector<PlaneTriangle> Triangles;
  std::vector<std::uint64_t> Stamp;
  std::uint64_t Query = 0;
};

// The boundary edges of a growing patch in the plane, in a uniform grid over its square
// [-R, R]^2, for the mapping's overlap test. A candidate triangle overlaps the patch if a
// boundary edge passes through its interior; where none does, the patch cannot cover the
// triangle either, except along its shared edge (a seam where the patch meets itself exactly,
// tested apart). Only boundary edges are held, so a query meets a few of them instead of every
// triangle near it. An edge goes inside the patch when the triangle across it joins: it stays
// in its cells, is recognised by that triangle's patch and unlinked when a query meets it.
class BoundaryGrid
{
public:
  void Reset(double radius, double cell)
  {
    this->Cells.Reset(Vec2(-radius, -radius), 2.0 * radius, cell);
    this->Edges.clear();
    this->Query = 0; // the stamps are the new patch's own
  }

  /// Edge p -> q of the patch with its half-edge id; `across` is the triangle across it when
  /// that triangle may still join the patch (the edge is then inside), else -1.
  void Add(const Vec2& p, const Vec2& q, std::int32_t across, std::int32_t halfEdge)
  {
    const int index = static_cast<int>(this->Edges.size());
    this->Edges.push_back({ { p.x(), p.y(), q.x(), q.y() }, across, halfEdge, 0 });
    int lo[2], hi[2];
    const double boxLo[2] = { std::min(p.x(), q.x()), std::min(p.y(), q.y()) };
    const double boxHi[2] = { std::max(p.x(), q.x()), std::max(p.y(), q.y()) };
    this->Cells.Range(boxLo, boxHi, lo, hi);
    for (int y = lo[1]; y <= hi[1]; ++y)
    {
      for (int x = lo[0]; x <= hi[0]; ++x)
      {
        this->Cells.Push(this->Cells.Cell(x, y), index);
      }
    }
  }

  /// Whether the triangle with these corners overlaps the patch `patch` (patchOf: the patch
  /// of each triangle), touching within `tolerance` allowed. (a, b) is its edge shared with
  /// the patch, whose own half-edge `shared` is not tested.
  bool Overlaps(const Vec2* corner, const Vec2& a, const Vec2& b, std::int32_t shared,
    const std::int32_t* patchOf, std::int32_t patch, double tolerance)
  {
    ++this->Query;
    const double tolerance2 = tolerance * tolerance;
    // The triangle's box and its extent along each of its edge normals, once per query. The
    // normals are not unit: a gap g along normal n is within tolerance when g <= tolerance |n|,
    // that is g <= 0 or g^2 <= tolerance^2 |n|^2 (no square root, no division).
    double lo[2], hi[2];
    for (int d = 0; d < 2; ++d)
    {
      lo[d] = std::min({ corner[0][d], corner[1][d], corner[2][d] });
      hi[d] = std::max({ corner[0][d], corner[1][d], corner[2][d] });
    }
    Vec2 normal[3];
    double extentLo[3], extentHi[3], slack[3];
    for (int k = 0; k < 3; ++k)
    {
      const Vec2 e = corner[k == 2 ? 0 : k + 1] - corner[k];
      normal[k] = Vec2(-e.y(), e.x());
      const double p0 = normal[k].dot(corner[0]), p1 = normal[k].dot(corner[1]),
                   p2 = normal[k].dot(corner[2]);
      extentLo[k] = std::min({ p0, p1, p2 });
      extentHi[k] = std::max({ p0, p1, p2 });
      slack[k] = tolerance2 * e.squaredNorm();
    }
    auto apart = [](double gap, double slack2) { return gap <= 0.0 || gap * gap <= slack2; };
    const Vec2 ab = b - a;
    const double ab2 = ab.squaredNorm();
    const Vec2 across(-ab.y(), ab.x());
    const double seamSlack = tolerance2 * ab2;
    int cellLo[2], cellHi[2];
    this->Cells.Range(lo, hi, cellLo, cellHi);
    for (int y = cellLo[1]; y <= cellHi[1]; ++y)
    {
      for (int x = cellLo[0]; x <= cellHi[0]; ++x)
      {
        int* link = &this->Cells.Head(this->Cells.Cell(x, y));
        while (*link >= 0)
        {
          const CellLists::Node& node = this->Cells.At(*link);
          Edge& e = this->Edges[node.Item];
          if (e.Across >= 0 && patchOf[e.Across] == patch)
          {
            *link = node.Next; // inside the patch now
            continue;
          }
          link = &this->Cells.At(*link).Next;
          if (e.Stamp == this->Query || e.HalfEdge == shared)
          {
            continue;
          }
          e.Stamp = this->Query;
          const Vec2 p(e.X[0], e.X[1]), q(e.X[2], e.X[3]);
          // Separating axes: the box, the triangle's edge normals, the segment's normal.
          bool crosses = std::max(p.x(), q.x()) > lo[0] + tolerance &&
            hi[0] > std::min(p.x(), q.x()) + tolerance &&
            std::max(p.y(), q.y()) > lo[1] + tolerance &&
            hi[1] > std::min(p.y(), q.y()) + tolerance;
          if (crosses)
          {
            // The segment's own normal first: it parts the triangle from the boundary edges
            // next to it along the front, the ones most often met.
            const Vec2 d = q - p;
            const Vec2 n(-d.y(), d.x());
            const double offset = n.dot(p);
            const double p0 = n.dot(corner[0]), p1 = n.dot(corner[1]), p2 = n.dot(corner[2]);
            const double segmentSlack = tolerance2 * d.squaredNorm();
            crosses = !apart(std::max({ p0, p1, p2 }) - offset, segmentSlack) &&
              !apart(offset - std::min({ p0, p1, p2 }), segmentSlack);
          }
          for (int k = 0; crosses && k < 3; ++k)
          {
            const double b0 = normal[k].dot(p), b1 = normal[k].dot(q);
            crosses = !apart(std::max(b0, b1) - extentLo[k], slack[k]) &&
              !apart(extentHi[k] - std::min(b0, b1), slack[k]);
          }
          if (crosses)
          {
            return true;
          }
          // Along the shared edge: a boundary edge on its line, over more than a point of it
          // (in units of |ab|: h = |ab| times the distance from the line, s = |ab| times the
          // coordinate along it).
          const double hp = across.dot(p - a), hq = across.dot(q - a);
          if (hp * hp <= seamSlack && hq * hq <= seamSlack)
          {
            const double sp = ab.dot(p - a), sq = ab.dot(q - a);
            const double common = std::min(std::max(sp, sq), ab2) - std::max(std::min(sp, sq), 0.0);
            if (!apart(common, seamSlack))
            {
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  size_t GetMemorySize() const
  {
    return this->Cells.GetMemorySize() + this->Edges.capacity() * sizeof(Edge);
  }

private:
  struct Edge
  {
    double X[4]; // p, q
    std::int32_t Across;
    std::int32_t HalfEdge;
    std::uint32_t Stamp;
  };

  CellLists Cells;
  std::vector<Edge> Edges;
  std::uint32_t Query = 0;
};

// Squared distance from x to the segment p-q.
LUMEN_HOT_INLINE double SegmentDistance2(const Vec2& x, const Vec2& p, const Vec2& q)
{
  const Vec2 d = q - p;
  const double d2 = d.squaredNorm();
  const double t = d2 > 0.0 ? std::clamp((x - p).dot(d) / d2, 0.0, 1.0) : 0.0;
  return (p + t * d - x).squaredNorm();
}

// The deferred overlap test of a finished patch. Each of its triangles is positively oriented
// in the plane (the fold and flip checks), so the number of them covering a point is the
// winding number of the patch's boundary around that point: the sum of the triangles' own,
// in which every edge shared in the plane with opposite directions cancels. Where the
// boundary is one simple closed curve that number is 0 or 1 everywhere, so the patch does not
// overlap itself. Nor does any part of it, and the per-step test rejects a triangle only for a
// real overlap with the part grown before it, so the per-step test grows this very patch.
// The curve is tested with a clearance: edges that are not neighbours along it must stay more
// than the tolerance apart, neighbours must not fold back onto each other. Anything else (two
// curves, a pinch, a crossing, a touch) sends the patch back to the per-step test.
class PatchBoundary
{
public:
  /// A new patch with `points` output points (local ids 0 .. points - 1) in [-R, R]^2.
  void Reset(int points, double radius, double cell)
  {
    this->Edges.clear();
    this->Out.assign(points, -1);
    this->Pinched = false;
    this->Cells.Reset(Vec2(-radius, -radius), 2.0 * radius, cell);
  }

  /// A boundary edge from local point `from` at p to local point `to` at q, in the direction
  /// that has the patch on its left.
  void Add(int from, int to, const Vec2& p, const Vec2& q)
  {
    if (this->Out[from] >= 0)
    {
      this->Pinched = true; // the boundary passes the point twice
      return;
    }
    this->Out[from] = static_cast<int>(this->Edges.size());
    this->Edges.push_back({ p, q, to, -1 });
  }

  bool IsOneSimpleLoop(double tolerance)
  {
    const int count = static_cast<int>(this->Edges.size());
    if (this->Pinched || count < 3)
    {
      return false;
    }
    // One cycle through every edge. (Every point has as many edges in as out, and at most
    // one out, so the edges form disjoint cycles.)
    int e = 0;
    for (int i = 0; i < count; ++i)
    {
      if (this->Edges[e].Position >= 0)
      {
        return false; // back at the start early: more than one curve
      }
      this->Edges[e].Position = i;
      e = this->Out[this->Edges[e].To];
      if (e < 0)
      {
        return false;
      }
    }
    // Every pair of edges sharing a grid cell.
    const double tolerance2 = tolerance * tolerance;
    for (int i = 0; i < count; ++i)
    {
      const Edge& edge = this->Edges[i];
      // Neighbours along the curve: the next edge must not run back along this one. Its far
      // end is |d1 x d2| / |d1| from this edge's line and this edge's start |d1 x d2| / |d2|
      // from its line: where both are over the tolerance, neither comes near the other edge.
      const Edge& next = this->Edges[this->Out[edge.To]];
      const Vec2 d1 = edge.Q - edge.P, d2 = next.Q - next.P;
      const double turn = Cross2(d1, d2);
      if (turn * turn <= tolerance2 * std::max(d1.squaredNorm(), d2.squaredNorm()) &&
        (SegmentDistance2(next.Q, edge.P, edge.Q) <= tolerance2 ||
          SegmentDistance2(edge.P, next.P, next.Q) <= tolerance2))
      {
        return false;
      }
      int lo[2], hi[2];
      const double boxLo[2] = { std::min(edge.P.x(), edge.Q.x()) - tolerance,
        std::min(edge.P.y(), edge.Q.y()) - tolerance };
      const double boxHi[2] = { std::max(edge.P.x(), edge.Q.x()) + tolerance,
        std::max(edge.P.y(), edge.Q.y()) + tolerance };
      this->Cells.Range(boxLo, boxHi, lo, hi);
      for (int y = lo[1]; y <= hi[1]; ++y)
      {
        for (int x = lo[0]; x <= hi[0]; ++x)
        {
          const int cell = this->Cells.Cell(x, y);
          for (int node = this->Cells.Head(cell); node >= 0; node = this->Cells.At(node).Next)
          {
            const Edge& other = this->Edges[this->Cells.At(node).Item];
            const int apart = std::abs(other.Position - edge.Position);
            if (apart != 1 && apart != count - 1 && Meet(edge, other, tolerance, tolerance2))
            {
              return false;
            }
          }
          this->Cells.Push(cell, i);
        }
      }
    }
    return true;
  }

  size_t GetMemorySize() const
  {
    return this->Edges.capacity() * sizeof(Edge) + this->Out.capacity() * sizeof(int) +
      this->Cells.GetMemorySize();
  }

private:
  struct Edge
  {
    Vec2 P, Q;
    int To;
    int Position; // along the curve
  };

  // Whether two segments cross or come within the tolerance (tolerance2 its square).
  LUMEN_HOT_INLINE static bool Meet(
    const Edge& a, const Edge& b, double tolerance, double tolerance2)
  {
    for (int d = 0; d < 2; ++d)
    {
      if (std::min(a.P[d], a.Q[d]) > std::max(b.P[d], b.Q[d]) + tolerance ||
        std::min(b.P[d], b.Q[d]) > std::max(a.P[d], a.Q[d]) + tolerance)
      {
        return false;
      }
    }
    // Apart when one lies on one side of the other's line, further from it than the
    // tolerance (a point's distance from the line along d is |d x (point - start)| / |d|).
    auto beside = [tolerance2](double o1, double o2, const Vec2& d)
    {
      return ((o1 > 0.0 && o2 > 0.0) || (o1 < 0.0 && o2 < 0.0)) &&
        std::min(o1 * o1, o2 * o2) > tolerance2 * d.squaredNorm();
    };
    const Vec2 da = a.Q - a.P, db = b.Q - b.P;
    const double o1 = Cross2(da, b.P - a.P), o2 = Cross2(da, b.Q - a.P);
    if (beside(o1, o2, da))
    {
      return false;
    }
    const double o3 = Cross2(db, a.P - b.P), o4 = Cross2(db, a.Q - b.P);
    if (beside(o3, o4, db))
    {
      return false;
    }
    if (o1 * o2 < 0.0 && o3 * o4 < 0.0)
    {
      return true; // they cross
    }
    // Otherwise their distance is an end point's from the other segment.
    return SegmentDistance2(a.P, b.P, b.Q) <= tolerance2 ||
      SegmentDistance2(a.Q, b.P, b.Q) <= tolerance2 ||
      SegmentDistance2(b.P, a.P, a.Q) <= tolerance2 ||
      SegmentDistance2(b.Q, a.P, a.Q) <= tolerance2;
  }

  std::vector<Edge> Edges;
  std::vector<int> Out; // per local point: the edge leaving it, -1
  bool Pinched = false;
  CellLists Cells;
};

// Mean and 95th percentile of v (reordered).
void MeanP95(std::vector<float>& v, double& mean, double& p95)
{
  const size_t n = v.size();
  const size_t k = std::min(n - 1, static_cast<size_t>(std::ceil(0.95 * n)) - 1);
  // The k-th smallest is the smallest of the m = n - k largest. For a patch (m is 1 to 20):
  // the largest of each of m blocks are m values, so the m-th largest is at least the least of
  // them. Only the values from there on (a few more than m) are kept, and a small sorted array
  // of the largest of those finds it: half the time of keeping the m largest of all the values
  // as they come, whose insertions the branch predictor cannot foresee.
  const size_t m = n - k;
  constexpr size_t MaximumM = 64; // patches of up to about 1,260 triangles
  if (m > MaximumM)
  {
    double sum = 0.0;
    for (float x : v)
    {
      sum += x;
    }
    mean = sum / static_cast<double>(n);
    std::nth_element(v.begin(), v.begin() + k, v.end());
    p95 = v[k];
    return;
  }
  float* const x = v.data();
  float bound = std::numeric_limits<float>::infinity();
  const size_t block = n / m;
  for (size_t b = 0; b < m; ++b)
  {
    // Four running maxima: one would be a chain of dependent comparisons.
    const float lowest = -std::numeric_limits<float>::infinity();
    float largest[4] = { lowest, lowest, lowest, lowest };
    size_t j = b * block;
    const size_t end = j + block;
    for (; j + 4 <= end; j += 4)
    {
      for (int lane = 0; lane < 4; ++lane)
      {
        largest[lane] = x[j + lane] > largest[lane] ? x[j + lane] : largest[lane];
      }
    }
    for (; j < end; ++j)
    {
      largest[0] = x[j] > largest[0] ? x[j] : largest[0];
    }
    for (int lane = 1; lane < 4; ++lane)
    {
      largest[0] = largest[lane] > largest[0] ? largest[lane] : largest[0];
    }
    bound = largest[0] < bound ? largest[0] : bound;
  }
  // The sum (in two parts, which do not wait on each other) and the values kept, compacted in
  // place without a branch, in one pass.
  double sums[2] = { 0.0, 0.0 };
  size_t kept = 0;
  size_t j = 0;
  for (; j + 2 <= n; j += 2)
  {
    const float a = x[j], b = x[j + 1];
    sums[0] += a;
    sums[1] += b;
    x[kept] = a;
    kept += a >= bound ? 1 : 0;
    x[kept] = b;
    kept += b >= bound ? 1 : 0;
  }
  for (; j < n; ++j)
  {
    const float a = x[j];
    sums[0] += a;
    x[kept] = a;
    kept += a >= bound ? 1 : 0;
  }
  mean = (sums[0] + sums[1]) / static_cast<double>(n);
  if (kept < m) // fewer only where NaNs are
  {
    p95 = std::numeric_limits<float>::quiet_NaN();
    return;
  }
  float top[MaximumM]; // ascending
  size_t count = 0;
  for (size_t i = 0; i < kept; ++i)
  {
    const float y = x[i];
    if (count < m)
    {
      size_t at = count++;
      for (; at > 0 && top[at - 1] > y; --at)
      {
        top[at] = top[at - 1];
      }
      top[at] = y;
    }
    else if (y > top[0])
    {
      size_t at = 1;
      for (; at < m && top[at] < y; ++at)
      {
        top[at - 1] = top[at];
      }
      top[at - 1] = y;
    }
  }
  p95 = top[0];
}

// A float's bits as an unsigned key in the same order (for non-NaN values).
std::uint32_t OrderedKey(float f)
{
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof(u));
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

// Mean and 95th percentile of the values of v that are not NaN, v left as it is: for a large v
// a histogram of the keys' top 16 bits finds the bucket holding the k-th value, then only that
// bucket is selected in. The same value as nth_element.
constexpr size_t KeyBuckets = 65536; // the top 16 bits of a key
void MeanP95FromHistogram(const std::vector<float>& v, const std::vector<std::uint32_t>& histogram,
  size_t count, double sum, double& mean, double& p95, std::vector<float>& bucket);

void MeanP95OfFinite(const std::vector<float>& v, double& mean, double& p95,
  std::vector<std::uint32_t>& histogram, std::vector<float>& bucket)
{
  if (v.size() < 65536)
  {
    bucket.clear();
    for (float x : v)
    {
      if (!std::isnan(x))
      {
        bucket.push_back(x);
      }
    }
    if (bucket.empty())
    {
      mean = p95 = 0.0;
      return;
    }
    MeanP95(bucket, mean, p95);
    return;
  }
  // One pass for the count, the sum and the histogram.
  histogram.assign(KeyBuckets, 0);
  size_t count = 0;
  double sum = 0.0;
  for (float x : v)
  {
    if (!std::isnan(x))
    {
      ++count;
      sum += x;
      ++histogram[OrderedKey(x) >> 16];
    }
  }
  MeanP95FromHistogram(v, histogram, count, sum, mean, p95, bucket);
}

// MeanP95OfFinite from its first pass made already: the count and sum of v's values that are
// not NaN and their histogram by the top 16 bits of their keys.
void MeanP95FromHistogram(const std::vector<float>& v, const std::vector<std::uint32_t>& histogram,
  size_t count, double sum, double& mean, double& p95, std::vector<float>& bucket)
{
  if (count == 0)
  {
    mean = p95 = 0.0;
    return;
  }
  mean = sum / static_cast<double>(count);
  const size_t k = std::min(count - 1, static_cast<size_t>(std::ceil(0.95 * count)) - 1);
  size_t below = 0;
  std::uint32_t b = 0;
  while (below + histogram[b] <= k)
  {
    below += histogram[b++];
  }
  bucket.clear();
  for (float x : v)
  {
    if (!std::isnan(x) && OrderedKey(x) >> 16 == b)
    {
      bucket.push_back(x);
    }
  }
  std::nth_element(bucket.begin(), bucket.begin() + (k - below), bucket.end());
  p95 = bucket[k - below];
}

DistortionStats Summarise(std::vector<float>& area, std::vector<float>& angle)
{
  DistortionStats s;
  if (area.empty())
  {
    return s;
  }
  MeanP95(area, s.AreaMean, s.AreaP95);
  MeanP95(angle, s.AngleMean, s.AngleP95);
  return s;
}

// Meshes from this size on are grown in two spatial halves at once (smaller ones are not worth
// a second thread and keep their patches whole).
constexpr vtkIdType MinimumTrianglesToSplit = 65536;
constexpr int SplitBins = 4096;

// The growth state of one spatial half of the mesh: per vertex the patch it was last placed in
// and its output point there (32-bit, as the dual graph), the seeds, the front, and, for the
// second half, its own output points and patches until they are merged after the first's.
// Each side's part on cache lines of its own: the two threads write their parts' members (the
// vectors' ends, the counters, the grid) all the time.
struct alignas(64) GrowthPart
{
  std::vector<std::array<std::int32_t, 2>> Placed; // (Stamp + patch, output point): one load
  // Patch p of this call is Stamp + p in Placed, and every call moves Stamp on past the last
  // call's ids, so Placed needs no clearing pass (only when the stamps would run out).
  std::int32_t Stamp = 0;
  std::int32_t NextStamp = 0;
  std::vector<std::int32_t> Seeds; // breadth-first seeds: triangles a patch stopped at
  std::vector<std::array<std::int32_t, 2>> Front; // (triangle, parent half-edge 3 parent + k)
  std::vector<float> PatchArea, PatchAngle;
  std::vector<std::int32_t> PointSource;
  std::vector<std::array<double, 2>> PointPlane;
  std::vector<std::array<float, 2>> PointTCoords;
  std::vector<PatchInfo> Patches;
  bool Finite = true; // every texture coordinate made is finite
  // Its edges that may be on its boundary, for the deferred overlap test: from and to (output
  // points, the patch on the left) and the triangle across that may still join it, else -1.
  std::vector<std::array<std::int32_t, 3>> Rim;
  bool Twisted = false; // two of its triangles run a shared edge the same way in the plane
  // For the mapping's percentiles of a split mesh: the grown triangles' area and angle
  // distortions that are not NaN, their sums and histograms by the top 16 bits of their keys,
  // taken as each patch closes (its values at hand) instead of in a pass over the mesh.
  std::vector<std::uint32_t> KeyHistogram[2];
  double KeySum[2] = { 0.0, 0.0 };
  size_t KeyCount[2] = { 0, 0 };
  vtkIdType Flipped = 0; // grown triangles mirrored against their patch
  vtkIdType Grown = 0;   // triangles of all grown patches
  bool Cancelled = false;
  BoundaryGrid Grid;
  PatchBoundary Boundary;

  size_t GetMemorySize() const
  {
    return Placed.capacity() * sizeof(Placed[0]) + Seeds.capacity() * sizeof(std::int32_t) +
      Front.capacity() * sizeof(Front[0]) +
      (PatchArea.capacity() + PatchAngle.capacity()) * sizeof(float) +
      PointSource.capacity() * sizeof(std::int32_t) +
      PointPlane.capacity() * sizeof(PointPlane[0]) +
      PointTCoords.capacity() * sizeof(PointTCoords[0]) + Patches.capacity() * sizeof(PatchInfo) +
      Rim.capacity() * sizeof(Rim[0]) + Grid.GetMemorySize() + Boundary.GetMemorySize() +
      (KeyHistogram[0].capacity() + KeyHistogram[1].capacity()) * sizeof(std::uint32_t);
  }
};

} // namespace

struct LappedTextureMapper::Workspace
{
  std::vector<signed char> Orientation;
  std::vector<signed char> Grower; // per triangle: the side that grows it, -1 when degenerate
  std::vector<signed char> Covered;
  std::vector<vtkIdType> Order;      // triangles patch by patch, in the order they were accepted
  std::vector<vtkIdType> PatchStart; // per patch: its first entry in Order
  std::vector<std::int32_t> PatchPoints;
  std::vector<float> AllArea, AllAngle;
  std::vector<float> PatchArea[2], PatchAngle[2];
  std::vector<std::uint32_t> Histogram[2];
  std::vector<float> Bucket[2];
  vtkIdType Flipped = 0; // grown triangles mirrored against their patch
  vtkIdType DegenerateCovered = 0;
  bool AllFinite = true; // every output point has finite texture coordinates
  vtkIdType Grown = 0;   // triangles of all grown patches
  GrowthPart Parts[2];
};

LappedTextureMapper::LappedTextureMapper()
  : Work(new Workspace)
{
}

LappedTextureMapper::~LappedTextureMapper() = default;

namespace
{
template <class T>
size_t Bytes(const std::vector<T>& v)
{
  return v.capacity() * sizeof(T);
}
} // namespace

size_t LappedTextureMapper::GetMemorySize() const
{
  const LappedTextureResult& r = this->Result;
  const Workspace& w = *this->Work;
  size_t n = Bytes(r.PatchOfTriangle) + Bytes(r.CornerPoint) + Bytes(r.PointSource) +
    Bytes(r.PointTCoords) + Bytes(r.PointPlane) + Bytes(r.AreaDistortion) +
    Bytes(r.AngleDistortion) + Bytes(r.Patches);
  n += Bytes(w.Orientation) + Bytes(w.Grower) + Bytes(w.Covered) + Bytes(w.Order) +
    Bytes(w.PatchStart) + Bytes(w.PatchPoints) + Bytes(w.AllArea) + Bytes(w.AllAngle) +
    w.Parts[0].GetMemorySize() + w.Parts[1].GetMemorySize();
  for (int half = 0; half < 2; ++half)
  {
    n += Bytes(w.PatchArea[half]) + Bytes(w.PatchAngle[half]) + Bytes(w.Histogram[half]) +
      Bytes(w.Bucket[half]);
  }
  return n;
}

const LappedTextureResult& LappedTextureMapper::Map(const double* points, const TriangleMesh& mesh,
  const DualGraph& graph, const LappedTextureParameters& parameters, const Progress& progress)
{
  parameters.Validate();
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType np = mesh.NumberOfPoints;
  const vtkIdType* conn = mesh.Connectivity;
  if (static_cast<vtkIdType>(graph.EdgeNeighbor.size()) != 3 * nt)
  {
    throw lumen::Error("lapped texture: the dual graph does not belong to this mesh");
  }
  // 32-bit ids: every output point belongs to a triangle corner, so 3 * nt bounds them all.
  if (3 * nt > MaxDualGraphIndex || np > MaxDualGraphIndex)
  {
    throw lumen::Error("lapped texture: " + std::to_string(nt) + " triangles and " +
      std::to_string(np) + " points; at most " + std::to_string(MaxDualGraphIndex / 3) +
      " triangles and " + std::to_string(MaxDualGraphIndex) + " points are supported");
  }
  Workspace& w = *this->Work;
  LappedTextureResult& result = this->Result;
  // Buffers are reused from the last call: no allocation when this mesh is no larger.
  // Every triangle gets a patch and its corner points (the grown ones as they are accepted,
  // the degenerate ones a patch each), so only PatchOfTriangle needs its -1, set in the first
  // pass below.
  result.PatchOfTriangle.resize(nt);
  result.CornerPoint.resize(3 * nt);
  result.AreaDistortion.resize(nt);
  result.AngleDistortion.resize(nt);
  result.PointSource.clear();
  result.PointTCoords.clear();
  result.PointPlane.clear();
  result.Patches.clear();
  // Patch borders duplicate vertices: about 1.3 np output points on tubes with 16 mm patches.
  // Reserving 1.5 np avoids the doubling a vector does when it outgrows its reserve (which took
  // the held memory from 1.2 to 1.5 times the mesh's on the 4 M triangle tube).
  result.PointSource.reserve(np + np / 2);
  result.PointTCoords.reserve(np + np / 2);
  result.PointPlane.reserve(np + np / 2);
  result.CoveredTriangles = 0;
  result.FlippedTriangles = 0;
  result.DegenerateTriangles = 0;
  result.Distortion = DistortionStats();
  if (nt == 0)
  {
    return result;
  }
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };

  w.Orientation.resize(nt);
  w.DegenerateCovered = 0;
  w.AllFinite = true;
  // Large meshes are split into two spatial halves grown at once (see the Workspace).
  const bool split = nt >= MinimumTrianglesToSplit;

  // The split axis: the longest of the finite points' box (every centroid lies in it).
  const double inf = std::numeric_limits<double>::infinity();
  double boxLo[2][3] = { { inf, inf, inf }, { inf, inf, inf } };
  double boxHi[2][3] = { { -inf, -inf, -inf }, { -inf, -inf, -inf } };
  if (split)
  {
    TwoHalves(np, TwoHalvesMinimum,
      [&](vtkIdType begin, vtkIdType end, int half)
      {
        // Bounds in locals, stored once: the two halves' slots share a cache line.
        double lo[3] = { inf, inf, inf };
        double hi[3] = { -inf, -inf, -inf };
        for (vtkIdType v = begin; v < end; ++v)
        {
          for (int d = 0; d < 3; ++d)
          {
            const double x = points[3 * v + d];
            if (std::isfinite(x))
            {
              lo[d] = std::min(lo[d], x);
              hi[d] = std::max(hi[d], x);
            }
          }
        }
        for (int d = 0; d < 3; ++d)
        {
          boxLo[half][d] = lo[d];
          boxHi[half][d] = hi[d];
        }
      });
  }
  int axis = 0;
  double lo[3], extent[3];
  for (int d = 0; d < 3; ++d)
  {
    lo[d] = std::min(boxLo[0][d], boxLo[1][d]);
    extent[d] = std::max(boxHi[0][d], boxHi[1][d]) - lo[d];
    axis = extent[d] > extent[axis] ? d : axis;
  }
  const double origin = lo[axis];
  const bool binned = split && std::isfinite(extent[axis]) && extent[axis] > 0.0;
  const double binScale = binned ? SplitBins / extent[axis] : 0.0;

  // The split: the median of the points along that axis, to a 1/4096 of the box (the same for
  // the same mesh, whatever the threads do; about the triangles' median, two to a vertex). Side
  // 1 grows every triangle whose centroid's bin is above splitBin.
  int splitBin = std::numeric_limits<std::uint16_t>::max();
  if (binned)
  {
    TwoHalves(np, TwoHalvesMinimum,
      [&](vtkIdType begin, vtkIdType end, int half)
      {
        std::vector<std::uint32_t>& histogram = w.Histogram[half];
        histogram.assign(SplitBins, 0);
        for (vtkIdType v = begin; v < end; ++v)
        {
          const double b = (points[3 * v + axis] - origin) * binScale;
          if (std::isfinite(b))
          {
            ++histogram[std::clamp(static_cast<int>(b), 0, SplitBins - 1)];
          }
        }
      });
    vtkIdType total = 0;
    for (int b = 0; b < SplitBins; ++b)
    {
      total += w.Histogram[0][b] + w.Histogram[1][b];
    }
    vtkIdType below = 0;
    splitBin = 0;
    while (splitBin < SplitBins - 1 &&
      2 * (below + w.Histogram[0][splitBin] + w.Histogram[1][splitBin]) < total)
    {
      below += w.Histogram[0][splitBin] + w.Histogram[1][splitBin];
      ++splitBin;
    }
  }

  // In one pass over the triangles: the degenerate ones, the mean edge length from every 16th
  // triangle's longest edge, and the side that grows each one (0 when the mesh is not split),
  // -1 for a degenerate one: one load says whether a side may take a triangle.
  w.Grower.resize(nt);
  double edgeSum[2] = { 0.0, 0.0 };
  vtkIdType edgeCount[2] = { 0, 0 };
  TwoHalves(nt, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      // Sums in locals, stored once: the two halves' slots share a cache line, and storing to
      // them per triangle made the two threads fight over it.
      double sum = 0.0;
      vtkIdType count = 0;
      signed char* const grower = w.Grower.data();
      std::int32_t* const patchOf = result.PatchOfTriangle.data();
      for (vtkIdType t = begin; t < end; ++t)
      {
        const vtkIdType* c = conn + 3 * t;
        const Vec3 p0 = P(c[0]), p1 = P(c[1]), p2 = P(c[2]);
        const double longest =
          std::max({ (p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm() });
        // Twice the area over 1e-12 times the longest edge squared, compared squared.
        const double twiceArea2 = (p1 - p0).cross(p2 - p0).squaredNorm();
        const bool isDegenerate = (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] ||
          !(twiceArea2 > 1e-24 * longest * longest));
        patchOf[t] = -1;
        if (t % 16 == 0)
        {
          sum += std::sqrt(longest);
          ++count;
        }
        signed char side = 0;
        if (binned)
        {
          // The centroid's bin, the division by 3 folded into the scale (no division here).
          const double b = (p0[axis] + p1[axis] + p2[axis] - 3.0 * origin) * (binScale / 3.0);
          const int where =
            std::isfinite(b) ? std::clamp(static_cast<int>(b), 0, SplitBins - 1) : 0;
          side = where > splitBin ? 1 : 0;
        }
        grower[t] = isDegenerate ? -1 : side;
      }
      edgeSum[half] = sum;
      edgeCount[half] = count;
    });
  const double meanEdge =
    (edgeSum[0] + edgeSum[1]) / std::max<vtkIdType>(1, edgeCount[0] + edgeCount[1]);

  const double radius = 0.5 * parameters.PatchSize;
  // Cells about an edge wide: a query meets a few cells of a few boundary edges each.
  const double cellSize = std::max(meanEdge, 2.0 * radius / 256.0);
  const double tolerance = 1e-9 * std::max(radius, meanEdge);
  const double maxStretch = parameters.MaxStretch;
  const double texScaleU = parameters.TexelsPerMm / parameters.TextureWidth;
  const double texScaleV = parameters.TexelsPerMm / parameters.TextureHeight;
  // A degenerate triangle is grown by no side.
  const auto degenerate = [&w](vtkIdType t) { return w.Grower[t] < 0; };

  // Grows the patches of one side, from that side's own seeds, never across the split: each
  // side writes only its own triangles and its own buffers (side 0 straight into the result),
  // with patch and point ids of its own, renumbered when the sides are merged.
  auto grow = [&](int side)
  {
    GrowthPart& s = w.Parts[side];
    std::vector<std::int32_t>& pointSource = side == 0 ? result.PointSource : s.PointSource;
    std::vector<std::array<double, 2>>& pointPlane = side == 0 ? result.PointPlane : s.PointPlane;
    std::vector<std::array<float, 2>>& pointTCoords =
      side == 0 ? result.PointTCoords : s.PointTCoords;
    std::vector<PatchInfo>& patches = side == 0 ? result.Patches : s.Patches;
    // Each patch's random rotation is drawn as it closes, from its side's own generator (side
    // 1's seeded apart), so the texture coordinates are made while its points are at hand.
    std::mt19937 random(side == 0 ? parameters.Seed : parameters.Seed ^ 0x9E3779B9u);
    std::uniform_real_distribution<double> angleDistribution(0.0, 2.0 * M_PI);
    s.Finite = true;
    if (side == 1)
    {
      pointSource.clear();
      pointPlane.clear();
      pointTCoords.clear();
      patches.clear();
      pointSource.reserve(np - np / 4);
      pointPlane.reserve(np - np / 4);
      pointTCoords.reserve(np - np / 4);
    }
    if (s.Placed.size() != static_cast<size_t>(np) ||
      s.NextStamp > std::numeric_limits<std::int32_t>::max() - nt)
    {
      s.Placed.assign(np, { -1, 0 });
      s.NextStamp = 0;
    }
    s.Stamp = s.NextStamp;
    s.NextStamp += static_cast<std::int32_t>(nt); // a call's patch ids are below nt
    const std::int32_t stamp = s.Stamp;
    s.Seeds.clear();
    s.Seeds.reserve(nt / 8);
    s.Front.clear();
    s.Flipped = 0;
    s.Grown = 0;
    s.Cancelled = false;
    for (int metric = 0; metric < 2; ++metric)
    {
      s.KeyHistogram[metric].assign(split ? KeyBuckets : 0, 0);
      s.KeySum[metric] = 0.0;
      s.KeyCount[metric] = 0;
    }
    BoundaryGrid& grid = s.Grid;
    // The hot arrays as plain pointers (the vectors do not change size here).
    std::int32_t* const patchOf = result.PatchOfTriangle.data();
    std::int32_t* const cornerPoint = result.CornerPoint.data();
    float* const areaDistortion = result.AreaDistortion.data();
    float* const angleDistortion = result.AngleDistortion.data();
    signed char* const orientation = w.Orientation.data();
    const signed char* const grower = w.Grower.data();
    const std::int32_t* const neighbor = graph.EdgeNeighbor.data();
    std::array<std::int32_t, 2>* const placed = s.Placed.data();
    const bool checkOverlap = parameters.CheckOverlap;
    bool checking = checkOverlap; // the per-step overlap test is on
    size_t seedHead = 0;
    vtkIdType nextUnvisited = 0;
    vtkIdType done = 0;
    vtkIdType reported = 0;
    vtkIdType patchCount = 0;
    double surface = 0.0;

    auto P = [points](vtkIdType v)
    { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };
    auto planeOf = [&](std::int32_t point)
    {
      const auto& q = pointPlane[point];
      return Vec2(q[0], q[1]);
    };
    auto place = [&](vtkIdType v, vtkIdType patch, const Vec2& uv)
    {
      const std::int32_t point = static_cast<std::int32_t>(pointSource.size());
      placed[v] = { stamp + static_cast<std::int32_t>(patch), point };
      pointSource.push_back(static_cast<std::int32_t>(v));
      pointPlane.push_back({ uv.x(), uv.y() });
      return point;
    };
    // Accepting a triangle also measures it (its corners are at hand): distortion, flip, area.
    // corner, xyz and point: its corners in its own order (plane, surface, output point).
    // `measured` says s1, s2, det and twiceArea already hold this triangle's measure (taken by
    // the closing check on the same corners).
    // `parent` is the triangle it was reached from (-1 for the seed).
    // The hot pointers captured by value (by reference, each use loads the closure's reference
    // and then the pointer).
    auto accept = [&, conn, patchOf, cornerPoint, areaDistortion, angleDistortion, orientation,
                    grower, neighbor, side](vtkIdType t, vtkIdType parent, vtkIdType patch,
                    signed char orient, const Vec2* corner, const Vec3* xyz,
                    const std::int32_t* point, bool measured, double s1, double s2, double det,
                    double twiceArea) LUMEN_HOT_LAMBDA
    {
      patchOf[t] = static_cast<std::int32_t>(patch);
      orientation[t] = orient;
      if (!measured)
      {
        Stretch(xyz[0], xyz[1], xyz[2], corner[0], corner[1], corner[2], s1, s2, det, twiceArea);
      }
      s.Flipped += det * orient <= 0.0 ? 1 : 0;
      const float area = static_cast<float>(std::abs(s1 * s2 - 1.0));
      const float angle = static_cast<float>(s2 > 0.0 ? s1 / s2 - 1.0 : HUGE_VAL);
      areaDistortion[t] = area;
      angleDistortion[t] = angle;
      s.PatchArea.push_back(area);
      s.PatchAngle.push_back(angle);
      surface += 0.5 * twiceArea;
      const vtkIdType* c = conn + 3 * t;
      for (int k = 0; k < 3; ++k)
      {
        const int k1 = k == 2 ? 0 : k + 1;
        cornerPoint[3 * t + k] = point[k];
        const std::int32_t n = neighbor[3 * t + k];
        // The other side's triangles are not read: another thread writes them.
        const bool mine = n >= 0 && grower[n] == side;
        const std::int32_t across = mine ? patchOf[n] : -1;
        if (mine && across < 0)
        {
          // Stored member by member: an array built on the stack and copied whole is two
          // 4-byte stores read back as one 8-byte load, which cannot be forwarded (a stall).
          auto& entry = s.Front.emplace_back();
          entry[0] = n;
          entry[1] = static_cast<std::int32_t>(3 * t + k);
        }
        if (mine && across == patch)
        {
          // Inside the patch, unless the two run the edge the same way in the plane (a patch
          // round a twisted strip); the parent runs it the other way (the fold check).
          if (!checking && n != parent)
          {
            const vtkIdType* cn = conn + 3 * n;
            const vtkIdType u = c[k], v = c[k1];
            const bool agree = (cn[0] == v && cn[1] == u) || (cn[1] == v && cn[2] == u) ||
              (cn[2] == v && cn[0] == u);
            s.Twisted = s.Twisted || agree != (orient == orientation[n]);
          }
          continue;
        }
        if (checking)
        {
          grid.Add(corner[k], corner[k1], mine && across < 0 ? n : -1,
            static_cast<std::int32_t>(3 * t + k));
        }
        else
        {
          // On the boundary, with the patch on its left, unless n joins later.
          const bool forward = orient > 0;
          auto& rim = s.Rim.emplace_back(); // member by member, as the front's entries
          rim[0] = forward ? point[k] : point[k1];
          rim[1] = forward ? point[k1] : point[k];
          rim[2] = mine && across < 0 ? n : -1;
        }
      }
      ++patchCount;
      ++done;
    };

    // Whether the finished patch's boundary is one simple closed curve (PatchBoundary): its rim
    // edges but those whose triangle across joined the patch later.
    auto boundaryIsSimple = [&](vtkIdType patch, std::int32_t firstPoint)
    {
      if (s.Twisted)
      {
        return false;
      }
      PatchBoundary& boundary = s.Boundary;
      boundary.Reset(static_cast<int>(pointSource.size()) - firstPoint, radius, cellSize);
      for (const auto& [from, to, across] : s.Rim)
      {
        if (across < 0 || patchOf[across] != patch)
        {
          boundary.Add(from - firstPoint, to - firstPoint, planeOf(from), planeOf(to));
        }
      }
      return boundary.IsOneSimpleLoop(tolerance);
    };

    while (true)
    {
      // The next seed: the first still uncovered triangle a previous patch stopped at (so
      // neighbouring patches line up), or the next uncovered triangle (another component).
      vtkIdType seed = -1;
      while (seedHead < s.Seeds.size() && seed < 0)
      {
        const vtkIdType candidate = s.Seeds[seedHead++];
        if (patchOf[candidate] < 0)
        {
          seed = candidate;
        }
      }
      while (seed < 0 && nextUnvisited < nt)
      {
        if (grower[nextUnvisited] == side && patchOf[nextUnvisited] < 0)
        {
          seed = nextUnvisited;
        }
        ++nextUnvisited;
      }
      if (seed < 0)
      {
        break;
      }
      if (progress.IsCancelled())
      {
        s.Cancelled = true;
        return;
      }
      const vtkIdType patch = static_cast<vtkIdType>(patches.size());
      const std::int32_t firstPoint = static_cast<std::int32_t>(pointSource.size());
      const size_t seedsBefore = s.Seeds.size();
      const vtkIdType flippedBefore = s.Flipped;
      auto growPatch = [&, conn, points, patchOf, orientation, placed, stamp, radius, maxStretch,
                         tolerance, neighbor]()
      {
        patchCount = 0;
        s.Front.clear();
        s.PatchArea.clear();
        s.PatchAngle.clear();
        s.Rim.clear();
        s.Twisted = false;
        surface = 0.0;
        size_t frontHead = 0;

        // The seed triangle in its own plane: a at the origin, b on the x axis, c above it.
        const vtkIdType* sc = conn + 3 * seed;
        {
          const Vec3 xyz[3] = { P(sc[0]), P(sc[1]), P(sc[2]) };
          const Vec3 &a = xyz[0], &b = xyz[1], &c = xyz[2];
          const Vec3 e1 = (b - a).normalized();
          const Vec3 e2 = (b - a).cross(c - a).normalized().cross(e1);
          const Vec2 ua(0.0, 0.0), ub((b - a).norm(), 0.0), uc((c - a).dot(e1), (c - a).dot(e2));
          const Vec2 centre = (ua + ub + uc) / 3.0;
          const Vec2 tri[3] = { ua - centre, ub - centre, uc - centre };
          std::int32_t point[3];
          for (int k = 0; k < 3; ++k)
          {
            point[k] = place(sc[k], patch, tri[k]);
          }
          if (checking)
          {
            grid.Reset(radius, cellSize);
          }
          accept(seed, -1, patch, 1, tri, xyz, point, false, 0.0, 0.0, 0.0, 0.0);
        }

        while (frontHead < s.Front.size())
        {
          // The front is a queue, so what comes next is known: fetch the vertex ids eight entries
          // ahead and, from those fetched before, the positions and placements four ahead (the
          // mesh is far larger than the cache, and each step would otherwise wait for them).
          if (frontHead + 8 < s.Front.size())
          {
            __builtin_prefetch(conn + 3 * static_cast<vtkIdType>(s.Front[frontHead + 8][0]));
            __builtin_prefetch(neighbor + 3 * static_cast<vtkIdType>(s.Front[frontHead + 8][0]));
          }
          if (frontHead + 4 < s.Front.size())
          {
            const vtkIdType* ahead = conn + 3 * static_cast<vtkIdType>(s.Front[frontHead + 4][0]);
            for (int k = 0; k < 3; ++k)
            {
              __builtin_prefetch(points + 3 * ahead[k]);
              __builtin_prefetch(placed + ahead[k]);
            }
          }
          const auto [t, parentEdge] = s.Front[frontHead++];
          if (patchOf[t] >= 0)
          {
            continue;
          }
          const vtkIdType parent = parentEdge / 3;
          const EdgeStep step = StepAcross(conn, t, parentEdge);
          const vtkIdType va = step.A, vb = step.B, vc = step.C, vf = step.F;
          const int fi = step.FreeCorner;
          const int fi1 = fi == 2 ? 0 : fi + 1, fi2 = fi == 0 ? 2 : fi - 1;
          const bool sameWinding = step.SameWinding;
          const signed char orient =
            static_cast<signed char>(sameWinding ? orientation[parent] : -orientation[parent]);
          const std::int32_t pa = placed[va][1], pb = placed[vb][1], pcc = placed[vc][1];
          const Vec2 ua = planeOf(pa), ub = planeOf(pb), uc = planeOf(pcc);
          const Vec3 xa = P(va), xb = P(vb), xf = P(vf);

          Vec2 uf;
          std::int32_t pf = -1;
          ChildFrame frame{};
          const bool isNew = placed[vf][0] != stamp + patch;
          if (isNew)
          {
            uf = UnfoldedUV(xa, xb, P(vc), xf, ua, ub, uc, frame);
            if (uf.squaredNorm() > radius * radius)
            {
              s.Seeds.push_back(t);
              continue; // the patch size
            }
          }
          else
          {
            pf = placed[vf][1];
            uf = planeOf(pf);
          }
          // Fold: the free vertex must land across the shared edge from the parent's third vertex.
          const double sideC = Cross2(ub - ua, uc - ua);
          const double sideF = Cross2(ub - ua, uf - ua);
          bool ok = sideC * sideF < 0.0;
          // The child's corners in its own order: f, then b, a or a, b.
          Vec2 corner[3];
          Vec3 xyz[3];
          corner[fi] = uf;
          xyz[fi] = xf;
          corner[fi1] = sameWinding ? ub : ua;
          xyz[fi1] = sameWinding ? xb : xa;
          corner[fi2] = sameWinding ? ua : ub;
          xyz[fi2] = sameWinding ? xa : xb;
          double s1 = 0.0, s2 = 0.0, det = 0.0, twiceArea = 0.0;
          if (ok && !isNew)
          {
            // Closing onto an already placed vertex: the map can stretch or flip. (A newly placed
            // vertex extends the parent's map by a rotation, so the child has the parent's
            // stretch and, across the edge, its orientation.)
            Stretch(
              xyz[0], xyz[1], xyz[2], corner[0], corner[1], corner[2], s1, s2, det, twiceArea);
            ok = det * orient > 0.0 && s1 <= maxStretch && s2 * maxStretch >= 1.0;
          }
          if (ok && checking)
          {
            ok = !grid.Overlaps(
              corner, ua, ub, parentEdge, patchOf, static_cast<std::int32_t>(patch), tolerance);
          }
          if (!ok)
          {
            s.Seeds.push_back(t);
            continue; // overlap, stretch or fold
          }
          if (isNew)
          {
            pf = place(vf, patch, uf);
            // Measured in the frame the unfolding built: corners (a, b, f), which is the
            // child's own order turned round when it runs the shared edge b -> a.
            StretchInFrame(frame.X1, frame.X2, frame.Y2, frame.D2Squared, frame.InvX1, frame.InvY2,
              ua, ub, uf, s1, s2, det, twiceArea);
            det = sameWinding ? -det : det;
          }
          std::int32_t point[3];
          point[fi] = pf;
          point[fi1] = sameWinding ? pb : pa;
          point[fi2] = sameWinding ? pa : pb;
          accept(t, parent, patch, orient, corner, xyz, point, true, s1, s2, det, twiceArea);
        }
      };
      // The overlap test deferred (PatchBoundary): the patch is grown without it, then its
      // boundary is checked, and only a patch whose boundary is not one simple closed curve is
      // grown again with the per-step test. The same patches either way, in far less time.
      checking = checkOverlap && !parameters.DeferOverlapTest;
      growPatch();
      if (checkOverlap && !checking &&
        !(s.Flipped == flippedBefore && boundaryIsSimple(patch, firstPoint)))
      {
        // Its triangles: the seed and those of the front it took.
        patchOf[seed] = -1;
        for (const auto& entry : s.Front)
        {
          if (patchOf[entry[0]] == patch)
          {
            patchOf[entry[0]] = -1;
          }
        }
        for (size_t point = firstPoint; point < pointSource.size(); ++point)
        {
          placed[pointSource[point]][0] = -1;
        }
        pointSource.resize(firstPoint);
        pointPlane.resize(firstPoint);
        s.Seeds.resize(seedsBefore);
        s.Flipped = flippedBefore;
        done -= patchCount;
        checking = true;
        growPatch();
      }

      PatchInfo info;
      info.Seed = seed;
      info.NumberOfTriangles = patchCount;
      s.Grown += patchCount;
      info.Area = surface;
      // Into the texture square: centred, at texels per mm, randomly rotated.
      info.Rotation = parameters.RandomRotation ? angleDistribution(random) : 0.0;
      {
        const double ca = std::cos(info.Rotation), sa = std::sin(info.Rotation);
        bool finite = true;
        for (size_t point = firstPoint; point < pointSource.size(); ++point)
        {
          const auto& uv = pointPlane[point];
          const std::array<float, 2> tcoords = { static_cast<float>(
                                                   0.5 + texScaleU * (ca * uv[0] - sa * uv[1])),
            static_cast<float>(0.5 + texScaleV * (sa * uv[0] + ca * uv[1])) };
          pointTCoords.push_back(tcoords);
          finite = finite && std::isfinite(tcoords[0]) && std::isfinite(tcoords[1]);
        }
        s.Finite = s.Finite && finite;
      }
      if (split)
      {
        for (int metric = 0; metric < 2; ++metric)
        {
          std::uint32_t* const histogram = s.KeyHistogram[metric].data();
          double sum = 0.0;
          size_t count = 0;
          for (const float x : metric == 0 ? s.PatchArea : s.PatchAngle)
          {
            if (!std::isnan(x))
            {
              ++histogram[OrderedKey(x) >> 16];
              sum += x;
              ++count;
            }
          }
          s.KeySum[metric] += sum;
          s.KeyCount[metric] += count;
        }
      }
      info.Distortion = Summarise(s.PatchArea, s.PatchAngle);
      patches.push_back(info);
      // Only an unsplit growth runs on the calling thread, where a report may throw.
      if (!split && done - reported > nt / 100)
      {
        reported = done;
        progress.Report(0.9 * static_cast<double>(done) / static_cast<double>(nt));
      }
    }
  };
  if (split)
  {
    vtkSMPTools::For(0, 2, 1,
      [&grow](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType side = begin; side < end; ++side)
        {
          grow(static_cast<int>(side));
        }
      });
  }
  else
  {
    grow(0);
  }
  progress.CheckCancelled();

  // Merge: side 1's patches and points after side 0's.
  GrowthPart& s0 = w.Parts[0];
  const std::int32_t patchOffset = static_cast<std::int32_t>(result.Patches.size());
  const std::int32_t pointOffset = static_cast<std::int32_t>(result.PointSource.size());
  vtkIdType grown = s0.Grown;
  vtkIdType flippedCount = s0.Flipped;
  if (split)
  {
    GrowthPart& s1 = w.Parts[1];
    // The two point arrays copied at once, one by each thread.
    TwoHalves(2, 0,
      [&](vtkIdType, vtkIdType, int half)
      {
        if (half == 0)
        {
          result.Patches.insert(result.Patches.end(), s1.Patches.begin(), s1.Patches.end());
          result.PointSource.insert(
            result.PointSource.end(), s1.PointSource.begin(), s1.PointSource.end());
          result.PointTCoords.insert(
            result.PointTCoords.end(), s1.PointTCoords.begin(), s1.PointTCoords.end());
        }
        else
        {
          result.PointPlane.insert(
            result.PointPlane.end(), s1.PointPlane.begin(), s1.PointPlane.end());
        }
      });
    grown += s1.Grown;
    flippedCount += s1.Flipped;
    TwoHalves(nt, TwoHalvesMinimum,
      [&](vtkIdType begin, vtkIdType end, int)
      {
        for (vtkIdType t = begin; t < end; ++t)
        {
          if (w.Grower[t] == 1) // side 1's (degenerate triangles are not grown)
          {
            result.PatchOfTriangle[t] += patchOffset;
            for (int k = 0; k < 3; ++k)
            {
              result.CornerPoint[3 * t + k] += pointOffset;
            }
          }
        }
      });
  }

  w.AllFinite = w.Parts[0].Finite && (!split || w.Parts[1].Finite);
  w.Grown = grown;
  w.Flipped = flippedCount;

  // Degenerate triangles: a patch each, laid along their longest edge (zero area in the plane).
  auto place = [&](vtkIdType v, vtkIdType patch, const Vec2& uv)
  {
    s0.Placed[v][0] = s0.Stamp + static_cast<std::int32_t>(patch);
    s0.Placed[v][1] = static_cast<std::int32_t>(result.PointSource.size());
    result.PointSource.push_back(static_cast<std::int32_t>(v));
    result.PointTCoords.push_back({ 0.0f, 0.0f });
    result.PointPlane.push_back({ uv.x(), uv.y() });
    w.PatchPoints.push_back(s0.Placed[v][1]);
  };
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (!degenerate(t))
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
    w.PatchPoints.clear();
    const Vec3 origin = P(c[0]);
    for (int k = 0; k < 3; ++k)
    {
      if (s0.Placed[c[k]][0] != s0.Stamp + patch)
      {
        place(c[k], patch, Vec2(direction.dot(P(c[k]) - origin), 0.0));
      }
      result.CornerPoint[3 * t + k] = s0.Placed[c[k]][1];
    }
    for (vtkIdType point : w.PatchPoints)
    {
      result.PointTCoords[point] = {
        static_cast<float>(0.5 + texScaleU * result.PointPlane[point][0]), 0.5f
      };
    }
    result.PatchOfTriangle[t] = static_cast<std::int32_t>(patch);
    result.AreaDistortion[t] = result.AngleDistortion[t] = std::numeric_limits<float>::quiet_NaN();
    PatchInfo info;
    info.Seed = t;
    info.NumberOfTriangles = 1;
    bool finite = true;
    for (int k = 0; k < 3; ++k)
    {
      const auto& tcoords = result.PointTCoords[result.CornerPoint[3 * t + k]];
      finite = finite && std::isfinite(tcoords[0]) && std::isfinite(tcoords[1]);
    }
    if (finite)
    {
      ++w.DegenerateCovered;
      info.Area = 0.5 * (P(c[1]) - P(c[0])).cross(P(c[2]) - P(c[0])).norm();
    }
    result.Patches.push_back(info);
    ++result.DegenerateTriangles;
  }

  if (w.AllFinite)
  {
    // Every grown triangle was measured as it was accepted, every patch as it closed.
    result.CoveredTriangles = w.Grown + w.DegenerateCovered;
    result.FlippedTriangles = w.Flipped;
    DistortionStats& s = result.Distortion;
    if (w.Grown > 0)
    {
      TwoHalves(nt, TwoHalvesMinimum,
        [&](vtkIdType, vtkIdType, int half)
        {
          const std::vector<float>& values =
            half == 0 ? result.AreaDistortion : result.AngleDistortion;
          double& mean = half == 0 ? s.AreaMean : s.AngleMean;
          double& p95 = half == 0 ? s.AreaP95 : s.AngleP95;
          if (!split)
          {
            MeanP95OfFinite(values, mean, p95, w.Histogram[half], w.Bucket[half]);
            return;
          }
          // The two sides' histograms, made as their patches closed.
          const GrowthPart& s0 = w.Parts[0];
          const GrowthPart& s1 = w.Parts[1];
          std::vector<std::uint32_t>& histogram = w.Histogram[half];
          histogram.resize(KeyBuckets);
          for (size_t b = 0; b < KeyBuckets; ++b)
          {
            histogram[b] = s0.KeyHistogram[half][b] + s1.KeyHistogram[half][b];
          }
          MeanP95FromHistogram(values, histogram, s0.KeyCount[half] + s1.KeyCount[half],
            s0.KeySum[half] + s1.KeySum[half], mean, p95, w.Bucket[half]);
        });
    }
  }
  else
  {
    this->MeasureAgain(points, mesh);
  }
  progress.Report(1.0);
  return result;
}

// The slow path, for a result with non-finite texture coordinates (only from non-finite input
// points): measures every triangle again from the output, leaving the uncovered ones out.
void LappedTextureMapper::MeasureAgain(const double* points, const TriangleMesh& mesh)
{
  Workspace& w = *this->Work;
  LappedTextureResult& result = this->Result;
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType* conn = mesh.Connectivity;
  // A degenerate triangle is grown by no side.
  const auto degenerate = [&w](vtkIdType t) { return w.Grower[t] < 0; };
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };
  // The triangles patch by patch (counting sort).
  const vtkIdType nPatches = static_cast<vtkIdType>(result.Patches.size());
  w.PatchStart.assign(nPatches + 1, 0);
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (result.PatchOfTriangle[t] >= 0)
    {
      ++w.PatchStart[result.PatchOfTriangle[t] + 1];
    }
  }
  for (vtkIdType patch = 0; patch < nPatches; ++patch)
  {
    w.PatchStart[patch + 1] += w.PatchStart[patch];
  }
  w.Order.resize(w.PatchStart[nPatches]);
  {
    std::vector<vtkIdType> next(w.PatchStart.begin(), w.PatchStart.end() - 1);
    for (vtkIdType t = 0; t < nt; ++t)
    {
      if (result.PatchOfTriangle[t] >= 0)
      {
        w.Order[next[result.PatchOfTriangle[t]]++] = t;
      }
    }
  }
  w.Covered.resize(nt);
  // Metrics, measured on the output coordinates (in mm of the patch plane), two halves at once.
  vtkIdType covered[2] = { 0, 0 }, flipped[2] = { 0, 0 };
  TwoHalves(nt, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      // Counted in locals, stored once: the halves' counters share a cache line.
      vtkIdType coveredHere = 0, flippedHere = 0;
      for (vtkIdType t = begin; t < end; ++t)
      {
        result.AreaDistortion[t] = result.AngleDistortion[t] = nan;
        w.Covered[t] = 0;
        if (result.PatchOfTriangle[t] < 0)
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
        w.Covered[t] = 1;
        ++coveredHere;
        if (degenerate(t))
        {
          continue;
        }
        const vtkIdType* c = conn + 3 * t;
        double s1, s2, det;
        TriangleStretch(P(c[0]), P(c[1]), P(c[2]), uv[0], uv[1], uv[2], s1, s2, det);
        flippedHere += det * w.Orientation[t] <= 0.0 ? 1 : 0;
        result.AreaDistortion[t] = static_cast<float>(std::abs(s1 * s2 - 1.0));
        result.AngleDistortion[t] = static_cast<float>(s2 > 0.0 ? s1 / s2 - 1.0 : HUGE_VAL);
      }
      covered[half] = coveredHere;
      flipped[half] = flippedHere;
    });
  result.CoveredTriangles = covered[0] + covered[1];
  result.FlippedTriangles = flipped[0] + flipped[1];

  // Per patch: surface area and distortion over its covered triangles; overall: over all
  // covered non-degenerate triangles.
  const vtkIdType patches = static_cast<vtkIdType>(result.Patches.size());
  TwoHalves(patches, TwoHalvesMinimum,
    [&](vtkIdType begin, vtkIdType end, int half)
    {
      std::vector<float>& area = w.PatchArea[half];
      std::vector<float>& angle = w.PatchAngle[half];
      for (vtkIdType patch = begin; patch < end; ++patch)
      {
        area.clear();
        angle.clear();
        double surface = 0.0;
        for (vtkIdType i = w.PatchStart[patch]; i < w.PatchStart[patch + 1]; ++i)
        {
          const vtkIdType t = w.Order[i];
          if (!w.Covered[t])
          {
            continue;
          }
          const vtkIdType* c = conn + 3 * t;
          surface += 0.5 * (P(c[1]) - P(c[0])).cross(P(c[2]) - P(c[0])).norm();
          if (!degenerate(t))
          {
            area.push_back(result.AreaDistortion[t]);
            angle.push_back(result.AngleDistortion[t]);
          }
        }
        result.Patches[patch].Area = surface;
        result.Patches[patch].Distortion = Summarise(area, angle);
      }
    });
  w.AllArea.clear();
  w.AllAngle.clear();
  for (vtkIdType t = 0; t < nt; ++t)
  {
    if (w.Covered[t] && !degenerate(t))
    {
      w.AllArea.push_back(result.AreaDistortion[t]);
      w.AllAngle.push_back(result.AngleDistortion[t]);
    }
  }
  if (!w.AllArea.empty())
  {
    DistortionStats& s = result.Distortion;
    TwoHalves(static_cast<vtkIdType>(nt), TwoHalvesMinimum,
      [&](vtkIdType, vtkIdType, int half)
      {
        if (half == 0)
        {
          MeanP95(w.AllArea, s.AreaMean, s.AreaP95);
        }
        else
        {
          MeanP95(w.AllAngle, s.AngleMean, s.AngleP95);
        }
      });
  }
}

SplotchLayers ComputeSplotchLayers(const double* points, const TriangleMesh& mesh,
  const DualGraph& graph, const LappedTextureResult& base,
  const LappedTextureParameters& parameters, double outerRadius, const Progress& progress)
{
  parameters.Validate();
  const vtkIdType nt = mesh.NumberOfTriangles;
  const vtkIdType np = mesh.NumberOfPoints;
  const vtkIdType* conn = mesh.Connectivity;
  if (static_cast<vtkIdType>(graph.EdgeNeighbor.size()) != 3 * nt ||
    static_cast<vtkIdType>(base.PatchOfTriangle.size()) != nt)
  {
    throw lumen::Error(
      "splotch layers: the dual graph or the mapping does not belong to this mesh");
  }
  if (!std::isfinite(outerRadius))
  {
    throw lumen::ParameterError("splotch radius must be a finite number of mm");
  }
  SplotchLayers layers;
  const double radius = 0.5 * parameters.PatchSize;
  if (nt == 0 || !(outerRadius > radius))
  {
    return layers;
  }
  auto P = [points](vtkIdType v)
  { return Vec3(points[3 * v], points[3 * v + 1], points[3 * v + 2]); };
  const vtkIdType nPatches = static_cast<vtkIdType>(base.Patches.size());
  const vtkIdType basePoints = static_cast<vtkIdType>(base.PointSource.size());

  // The base triangles patch by patch (counting sort), and which are degenerate.
  std::vector<vtkIdType> start(nPatches + 1, 0), order(nt);
  std::vector<signed char> degenerate(nt, 0);
  double edgeSum = 0.0;
  vtkIdType edgeCount = 0;
  for (vtkIdType t = 0; t < nt; ++t)
  {
    const vtkIdType patch = base.PatchOfTriangle[t];
    if (patch < 0 || patch >= nPatches)
    {
      throw lumen::Error("splotch layers: triangle " + std::to_string(t) + " has no patch");
    }
    ++start[patch + 1];
    const vtkIdType* c = conn + 3 * t;
    const Vec3 p0 = P(c[0]), p1 = P(c[1]), p2 = P(c[2]);
    const double longest =
      std::max({ (p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm() });
    degenerate[t] = (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] ||
      !((p1 - p0).cross(p2 - p0).norm() > 1e-12 * longest));
    if (t % 16 == 0)
    {
      edgeSum += std::sqrt(longest);
      ++edgeCount;
    }
  }
  for (vtkIdType patch = 0; patch < nPatches; ++patch)
  {
    start[patch + 1] += start[patch];
  }
  {
    std::vector<vtkIdType> next(start.begin(), start.end() - 1);
    for (vtkIdType t = 0; t < nt; ++t)
    {
      order[next[base.PatchOfTriangle[t]]++] = t;
    }
  }
  const double meanEdge = edgeSum / std::max<vtkIdType>(1, edgeCount);
  const double cellSize = std::max(1.5 * meanEdge, 2.0 * outerRadius / 256.0);
  const double tolerance = 1e-9 * std::max(outerRadius, meanEdge);
  const double texScaleU = parameters.TexelsPerMm / parameters.TextureWidth;
  const double texScaleV = parameters.TexelsPerMm / parameters.TextureHeight;

  // Per vertex and triangle: the patch that last placed / took it (stamps, never cleared).
  std::vector<vtkIdType> vertexPatch(np, -1), vertexPoint(np, -1);
  std::vector<Vec2> vertexUV(np);
  std::vector<vtkIdType> trianglePatch(nt, -1);
  std::vector<signed char> orientation(nt, 0);
  std::vector<std::array<vtkIdType, 2>> front;
  PatchGrid grid;
  for (vtkIdType patch = 0; patch < nPatches; ++patch)
  {
    const vtkIdType first = start[patch], last = start[patch + 1];
    if (last - first == 0 || degenerate[order[first]])
    {
      continue;
    }
    grid.Reset(Vec2::Zero(), outerRadius, cellSize);
    front.clear();
    const double angle = base.Patches[patch].Rotation;
    const double ca = std::cos(angle), sa = std::sin(angle);
    // The patch's own triangles: their plane coordinates, orientation (a connected patch keeps
    // one, measured here as the sign of the map) and the grid.
    for (vtkIdType i = first; i < last; ++i)
    {
      const vtkIdType t = order[i];
      const vtkIdType* c = conn + 3 * t;
      Vec2 corner[3];
      for (int k = 0; k < 3; ++k)
      {
        const vtkIdType point = base.CornerPoint[3 * t + k];
        corner[k] = Vec2(base.PointPlane[point][0], base.PointPlane[point][1]);
        vertexPatch[c[k]] = patch;
        vertexPoint[c[k]] = point;
        vertexUV[c[k]] = corner[k];
      }
      double s1, s2, det;
      TriangleStretch(P(c[0]), P(c[1]), P(c[2]), corner[0], corner[1], corner[2], s1, s2, det);
      orientation[t] = det > 0.0 ? 1 : -1;
      trianglePatch[t] = patch;
      grid.Add(PlaneTriangle(corner));
    }
    for (vtkIdType i = first; i < last; ++i)
    {
      const vtkIdType t = order[i];
      for (int k = 0; k < 3; ++k)
      {
        const vtkIdType n = graph.EdgeNeighbor[3 * t + k];
        if (n >= 0 && trianglePatch[n] != patch && !degenerate[n])
        {
          front.push_back({ n, 3 * t + k });
        }
      }
    }
    // Growth past the patch's own border, as in the mapping, up to the outer radius.
    for (size_t head = 0; head < front.size(); ++head)
    {
      const auto [t, parentEdge] = front[head];
      if (trianglePatch[t] == patch)
      {
        continue;
      }
      const vtkIdType parent = parentEdge / 3;
      const EdgeStep step = StepAcross(conn, t, parentEdge);
      const vtkIdType va = step.A, vb = step.B, vc = step.C, vf = step.F;
      const vtkIdType* tc = conn + 3 * t;
      const bool sameWinding = step.SameWinding;
      const signed char orient =
        static_cast<signed char>(sameWinding ? orientation[parent] : -orientation[parent]);
      const Vec2 ua = vertexUV[va], ub = vertexUV[vb], uc = vertexUV[vc];
      const bool isNew = vertexPatch[vf] != patch;
      Vec2 uf;
      if (isNew)
      {
        ChildFrame frame;
        uf = UnfoldedUV(P(va), P(vb), P(vc), P(vf), ua, ub, uc, frame);
        if (uf.squaredNorm() > outerRadius * outerRadius)
        {
          continue;
        }
      }
      else
      {
        uf = vertexUV[vf];
      }
      bool ok = Cross2(ub - ua, uc - ua) * Cross2(ub - ua, uf - ua) < 0.0;
      Vec2 corner[3];
      for (int i = 0; i < 3; ++i)
      {
        corner[i] = tc[i] == vf ? uf : vertexUV[tc[i]];
      }
      if (ok && !isNew)
      {
        double s1, s2, det;
        TriangleStretch(P(tc[0]), P(tc[1]), P(tc[2]), corner[0], corner[1], corner[2], s1, s2, det);
        ok = det * orient > 0.0 && s1 <= parameters.MaxStretch && s2 * parameters.MaxStretch >= 1.0;
      }
      if (ok)
      {
        const PlaneTriangle candidate(corner);
        ok = !parameters.CheckOverlap || !grid.Overlaps(candidate, tolerance);
        if (ok)
        {
          grid.Add(candidate);
        }
      }
      if (!ok)
      {
        continue;
      }
      if (isNew)
      {
        vertexPatch[vf] = patch;
        vertexUV[vf] = uf;
        vertexPoint[vf] = basePoints + static_cast<vtkIdType>(layers.PointSource.size());
        layers.PointSource.push_back(vf);
        layers.PointTCoords.push_back(
          { static_cast<float>(0.5 + texScaleU * (ca * uf.x() - sa * uf.y())),
            static_cast<float>(0.5 + texScaleV * (sa * uf.x() + ca * uf.y())) });
      }
      trianglePatch[t] = patch;
      orientation[t] = orient;
      layers.Triangle.push_back(t);
      layers.Patch.push_back(patch);
      for (int i = 0; i < 3; ++i)
      {
        layers.CornerPoint.push_back(vertexPoint[tc[i]]);
        const vtkIdType n = graph.EdgeNeighbor[3 * t + i];
        if (n >= 0 && trianglePatch[n] != patch && !degenerate[n])
        {
          front.push_back({ n, 3 * t + i });
        }
      }
    }
    if (patch % 256 == 0)
    {
      progress.Report(static_cast<double>(patch) / static_cast<double>(nPatches));
    }
  }
  progress.Report(1.0);
  return layers;
}

LappedTextureResult ComputeLappedTexture(const double* points, const TriangleMesh& mesh,
  const DualGraph& graph, const LappedTextureParameters& parameters, const Progress& progress)
{
  LappedTextureMapper mapper;
  mapper.Map(points, mesh, graph, parameters, progress);
  return mapper.TakeResult();
}

} // namespace texture
} // namespace lumen
