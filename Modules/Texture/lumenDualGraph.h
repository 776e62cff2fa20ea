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
constexpr vtkIdType BoundaryEdge = -1;
constexpr vtkIdType NonManifoldEdge = -2;

/// Triangles as three vertex ids each (Connectivity has 3 * NumberOfTriangles entries).
struct TriangleMesh
{
  const vtkIdType* Connectivity = nullptr;
  vtkIdType NumberOfTriangles = 0;
  vtkIdType NumberOfPoints = 0;
};

/// The dual graph as edge neighbours: EdgeNeighbor[3 t + k] is the triangle across edge k of
/// triangle t (edge k joins corners k and (k + 1) % 3), or BoundaryEdge, or NonManifoldEdge. The
/// triangles around each non-manifold edge are in NonManifoldTriangles (all pairs of them are
/// dual-graph edges, as in Algorithm 1).
struct DualGraph
{
  std::vector<vtkIdType> EdgeNeighbor;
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
/// is outside [0, NumberOfPoints).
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
  template <class Index, class Entry>
  void BuildWith(const TriangleMesh& mesh, std::vector<Index>& start, std::vector<Entry>& bucket);

  DualGraph Graph;
  // Bucket entries hold (larger vertex, half-edge): packed in 64 bits when ids fit in 32.
  std::vector<std::uint32_t> Start32;
  std::vector<std::uint64_t> Bucket32;
  std::vector<std::uint64_t> Start64;
  std::vector<std::array<std::uint64_t, 2>> Bucket64;
  // Per half of the vertex range (the second built on another thread).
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
