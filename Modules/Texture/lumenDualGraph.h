// The dual graph of a triangle mesh: one node per triangle, one edge per pair of triangles that
// share a mesh edge (the 2013 report's Algorithm 1, generateGraphFromMesh, §4.3). Boundary edges
// (one triangle) and non-manifold edges (three or more triangles) are reported.
//
// Three implementations that give the same graph:
// - BuildDualGraphFaithful: Algorithm 1 as written — a triplet <u, v, t> per edge (u < v), the
//   triplets sorted, equal (u, v) pairs linked. The reference.
// - BuildDualGraph: a counting sort of the half-edges by their smaller vertex id into
//   preallocated buckets, then one pass over each (small) bucket. The one Lumen uses.
// - BuildDualGraphVtk: vtkPolyData::BuildLinks + GetCellEdgeNeighbors, the VTK peer.
//
// Triangles with a repeated vertex id have no well-defined edges: they are left out of the graph
// (no neighbours) and listed in DegenerateTriangles by every implementation.
#ifndef lumenDualGraph_h
#define lumenDualGraph_h

#include <vtkType.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace texture
{

/// A mesh edge (U < V) and how many triangles use it.
struct MeshEdge
{
  vtkIdType U = 0;
  vtkIdType V = 0;
  vtkIdType Count = 0;
  bool operator==(const MeshEdge& o) const { return U == o.U && V == o.V && Count == o.Count; }
  bool operator<(const MeshEdge& o) const { return U != o.U ? U < o.U : V < o.V; }
};

/// Marks in DualGraph::EdgeNeighbor for an edge that has no single neighbour.
constexpr std::int32_t BoundaryEdge = -1;
constexpr std::int32_t NonManifoldEdge = -2;

/// The fast dual graph and the lapped texture mapping use 32-bit ids: 3 * triangles and the
/// number of points must not pass this (a mesh that large would not fit in memory here anyway).
constexpr vtkIdType MaxDualGraphIndex = 0x7fffffff;

/// Triangles as three vertex ids each (Connectivity has 3 * NumberOfTriangles entries).
struct TriangleMesh
{
  const vtkIdType* Connectivity = nullptr;
  vtkIdType NumberOfTriangles = 0;
  vtkIdType NumberOfPoints = 0;
};

/// The dual graph as edge neighbours: EdgeNeighbor[3 t + k] is the triangle across edge k of
/// triangle t (edge k joins corners k and (k + 1) % 3), or BoundaryEdge, or NonManifoldEdge (as
/// 32-bit ids: half the memory of 64-bit ones, see MaxDualGraphIndex). The
/// triangles around each non-manifold edge are in NonManifoldTriangles (all pairs of them are
/// dual-graph edges, as in Algorithm 1).
struct DualGraph
{
  std::vector<std::int32_t> EdgeNeighbor;
  std::vector<MeshEdge> BoundaryEdges;                      // sorted by (U, V); Count is 1
  std::vector<MeshEdge> NonManifoldEdges;                   // sorted by (U, V); Count >= 3
  std::vector<std::vector<vtkIdType>> NonManifoldTriangles; // per NonManifoldEdges entry, sorted
  std::vector<vtkIdType> DegenerateTriangles;               // sorted
};

/// Algorithm 1's own output: the graph's edges as (t1, t2) pairs, t1 < t2, in the order the
/// sorted triplets give them, plus the same boundary/non-manifold/degenerate reports.
struct DualGraphEdgeList
{
  vtkIdType NumberOfTriangles = 0;
  std::vector<std::array<vtkIdType, 2>> Edges;
  std::vector<MeshEdge> BoundaryEdges;
  std::vector<MeshEdge> NonManifoldEdges;
  std::vector<vtkIdType> DegenerateTriangles;
};

/// Fast dual graph (counting sort by the smaller vertex id). Throws lumen::Error when a vertex id
/// is outside [0, NumberOfPoints) or the mesh is larger than MaxDualGraphIndex allows.
DualGraph BuildDualGraph(const TriangleMesh& mesh);

/// The fast dual graph with buffers kept between calls (no allocation when the next mesh is no
/// larger): for rebuilding the graph of a mesh being edited.
class DualGraphBuilder
{
public:
  const DualGraph& Build(const TriangleMesh& mesh);
  const DualGraph& GetGraph() const { return this->Graph; }
  DualGraph&& TakeGraph() { return std::move(this->Graph); }
  /// Bytes held: the graph (output) and the working buffers (capacities).
  std::size_t GetMemorySize() const;

private:
  DualGraph Graph;
  // Per half of the triangles (the second counted and scattered on another thread): the counts
  // per smaller vertex, then where that half writes its next entry of each vertex.
  std::vector<std::uint32_t> Next[2];
  // The half-edges bucketed by smaller vertex: (larger vertex << 32) | half-edge.
  std::vector<std::uint64_t> Bucket;
  // Per half (of the triangles, then of the vertex range): reports joined in order.
  std::vector<vtkIdType> Degenerate[2];
  std::vector<MeshEdge> Boundary[2], NonManifold[2];
  std::vector<std::vector<vtkIdType>> Around[2];
};

/// The report's Algorithm 1, faithfully (sorted triplets). Same error policy.
DualGraphEdgeList BuildDualGraphFaithful(const TriangleMesh& mesh);

/// The VTK peer: BuildLinks + GetCellEdgeNeighbors on a polydata of triangles only.
DualGraph BuildDualGraphVtk(vtkPolyData* triangles);

/// Each triangle's neighbour set (sorted, with multiplicity) as offsets + ids: the common form
/// the three implementations are compared in.
struct NeighborSets
{
  std::vector<vtkIdType> Offsets; // NumberOfTriangles + 1
  std::vector<vtkIdType> Ids;
  bool operator==(const NeighborSets& o) const { return Offsets == o.Offsets && Ids == o.Ids; }
};
NeighborSets ToNeighborSets(const DualGraph& graph);
NeighborSets ToNeighborSets(const DualGraphEdgeList& graph);

/// The triangles (polys) of a polydata as a TriangleMesh. Throws lumen::Error when a polygon is
/// not a triangle. The view points into the polydata's own 64-bit connectivity when it has one,
/// otherwise into `storage`; it is valid while both live.
TriangleMesh ViewTriangles(vtkPolyData* mesh, std::vector<vtkIdType>& storage);

} // namespace texture
} // namespace lumen

#endif
