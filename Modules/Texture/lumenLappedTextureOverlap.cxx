#include "lumenLappedTextureOverlap.h"

#include <algorithm>
#include <cstdlib>

namespace lumen
{
namespace texture
{
namespace detail
{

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

bool PatchGrid::Overlaps(const PlaneTriangle& t, double tolerance)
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

void PatchGrid::Add(const PlaneTriangle& t)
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

// Whether two segments cross or come within the tolerance (tolerance2 its square).
bool PatchBoundary::Meet(const Edge& a, const Edge& b, double tolerance, double tolerance2)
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
    SegmentDistance2(b.P, a.P, a.Q) <= tolerance2 || SegmentDistance2(b.Q, a.P, a.Q) <= tolerance2;
}

bool PatchBoundary::IsOneSimpleLoop(double tolerance)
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

} // namespace detail
} // namespace texture
} // namespace lumen
