// The peers Lumen's dual graph (lumen::mesh::BuildDualGraph) is checked and timed against, for
// the tests and benchmarks only: the 2013 report's Algorithm 1 as written (sorted triplets) and
// VTK's edge neighbours (vtkPolyData::BuildLinks + GetCellEdgeNeighbors), and the common form
// the three are compared in.
#ifndef lumenDualGraphPeers_h
#define lumenDualGraphPeers_h

#include "lumenDualGraph.h"

#include <array>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace test
{

/// Algorithm 1's own output: the graph's edges as (t1, t2) pairs, t1 < t2, in the order the
/// sorted triplets give them, plus the same boundary/non-manifold/degenerate reports.
struct DualGraphEdgeList
{
  vtkIdType NumberOfTriangles = 0;
  std::vector<std::array<vtkIdType, 2>> Edges;
  std::vector<mesh::MeshEdge> BoundaryEdges;
  std::vector<mesh::MeshEdge> NonManifoldEdges;
  std::vector<vtkIdType> DegenerateTriangles;
};

/// The report's Algorithm 1, faithfully (sorted triplets). Throws lumen::Error when a vertex id
/// is outside [0, NumberOfPoints), as BuildDualGraph does.
DualGraphEdgeList BuildDualGraphFaithful(const mesh::TriangleMesh& mesh);

/// The VTK peer: BuildLinks + GetCellEdgeNeighbors on a polydata of triangles only.
mesh::DualGraph BuildDualGraphVtk(vtkPolyData* triangles);

/// Each triangle's neighbour set (sorted, with multiplicity) as offsets + ids: the common form
/// the three implementations are compared in.
struct NeighborSets
{
  std::vector<vtkIdType> Offsets; // NumberOfTriangles + 1
  std::vector<vtkIdType> Ids;
  bool operator==(const NeighborSets& o) const { return Offsets == o.Offsets && Ids == o.Ids; }
};
NeighborSets ToNeighborSets(const mesh::DualGraph& graph);
NeighborSets ToNeighborSets(const DualGraphEdgeList& graph);

} // namespace test
} // namespace lumen

#endif
