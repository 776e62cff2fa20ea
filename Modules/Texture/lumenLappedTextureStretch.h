// Internal to Lumen::Texture: the unfolding and stretch maths of the lapped texture mapping (the
// 2013 report's §4.2), small enough to be inlined into the patch growth, which calls them at
// every step.
#ifndef lumenLappedTextureStretch_h
#define lumenLappedTextureStretch_h

#include <vtkType.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

// The growth's small steps are forced inline: called, they would pass their Eigen vectors
// through memory.
#if defined(__GNUC__)
#define LUMEN_HOT_INLINE [[gnu::always_inline]] inline
#else
#define LUMEN_HOT_INLINE inline
#endif

namespace lumen
{
namespace texture
{
namespace detail
{

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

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

inline double Cross2(const Vec2& a, const Vec2& b)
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

// Squared distance from x to the segment p-q.
LUMEN_HOT_INLINE double SegmentDistance2(const Vec2& x, const Vec2& p, const Vec2& q)
{
  const Vec2 d = q - p;
  const double d2 = d.squaredNorm();
  const double t = d2 > 0.0 ? std::clamp((x - p).dot(d) / d2, 0.0, 1.0) : 0.0;
  return (p + t * d - x).squaredNorm();
}

} // namespace detail
} // namespace texture
} // namespace lumen

#endif
