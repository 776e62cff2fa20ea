// The dual graph of a triangle mesh: one node per triangle, one edge per pair of triangles that
// share a mesh edge (the 2013 report's Algorithm 1, generateGraphFromMesh, §4.3), held as each
// triangle's edge neighbours. Boundary edges (one triangle) and non-manifold edges (three or more
// triangles) are reported. The lapped texture mapping grows its patches over it and the slice
// centroids trace each plane's contour through it.
//
// BuildDualGraph gives the same graph as Algorithm 1 as written (a triplet <u, v, t> per edge,
// the triplets sorted, equal (u, v) pairs linked) by a counting sort of the half-edges by their
// smaller vertex id into preallocated buckets, then one pass over each (small) bucket. The tests
// and benchmarks compare it with Algorithm 1 and with VTK's BuildLinks + GetCellEdgeNeighbors.
//
// Triangles with a repeated vertex id have no well-defined edges: they are left out of the graph
// (no neighbours) and listed in DegenerateTriangles.
#ifndef lumenDualGraph_h
#define lumenDualGraph_h

#include "lumenProgress.h"
#include "lumenTriangleMesh.h"

#include <vtkType.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace lumen
{
namespace mesh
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

/// The dual graph and the lapped texture mapping use 32-bit ids: 3 * triangles and the
/// number of points must not pass this (a mesh that large would not fit in memory here anyway).
constexpr vtkIdType MaxDualGraphIndex = 0x7fffffff;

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

/// The dual graph (counting sort by the smaller vertex id). Throws lumen::Error when a vertex id
/// is outside [0, NumberOfPoints) or the mesh is larger than MaxDualGraphIndex allows. Reports
/// progress after each of its passes over the mesh and throws lumen::CancelledError soon after
/// `progress` is cancelled.
DualGraph BuildDualGraph(const TriangleMesh& mesh, const Progress& progress = Progress());

/// The dual graph with buffers kept between calls (no allocation when the next mesh is no
/// larger): for rebuilding the graph of a mesh being edited.
class DualGraphBuilder
{
public:
  const DualGraph& Build(const TriangleMesh& mesh, const Progress& progress = Progress());
  const DualGraph& GetGraph() const { return this->Graph; }
  DualGraph&& TakeGraph() { return std::move(this->Graph); }
  /// Bytes held: the graph (output) and the working buffers (capacities).
  std::size_t GetMemorySize() const;

private:
  // The passes of Build: the half-edges counted per smaller vertex (and the ids checked), put
  // into their vertices' buckets, the buckets' runs linked, the halves' reports joined.
  void CountHalfEdges(const TriangleMesh& mesh, const Progress& progress);
  void ScatterHalfEdges(const TriangleMesh& mesh, const Progress& progress);
  void LinkBuckets(vtkIdType np, const Progress& progress);
  void JoinReports();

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

} // namespace mesh
} // namespace lumen

#endif
