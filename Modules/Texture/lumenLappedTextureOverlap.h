// Internal to Lumen::Texture: the overlap tests of the lapped texture mapping. A patch must not
// overlap itself in the plane (Praun et al.'s lapped textures need a one-to-one map within a
// patch): BoundaryGrid tests each candidate triangle against the growing patch's boundary
// edges, PatchBoundary checks a finished patch's boundary at once (the deferred test) and
// PatchGrid tests a splotch's candidates against the triangles it holds.
#ifndef lumenLappedTextureOverlap_h
#define lumenLappedTextureOverlap_h

#include "lumenLappedTextureStretch.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lumen
{
namespace texture
{
namespace detail
{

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
bool TrianglesOverlap(const PlaneTriangle& p, const PlaneTriangle& q, double tolerance);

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
  bool Overlaps(const PlaneTriangle& t, double tolerance);
  void Add(const PlaneTriangle& t);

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

  bool IsOneSimpleLoop(double tolerance);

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
  static bool Meet(const Edge& a, const Edge& b, double tolerance, double tolerance2);

  std::vector<Edge> Edges;
  std::vector<int> Out; // per local point: the edge leaving it, -1
  bool Pinched = false;
  CellLists Cells;
};

} // namespace detail
} // namespace texture
} // namespace lumen

#endif
