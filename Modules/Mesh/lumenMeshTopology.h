// The shape of a surface mesh brought from another tool, as one warning when it is not one
// closed, consistently wound piece (the issue's §5, meshes from other tools): how many
// components it has (with their triangle counts and bounds, largest first), how many boundary
// loops (holes, with their edge counts), and how many edges its neighbouring triangles traverse
// in the same direction (inconsistent winding). Components are point-connected, as
// vtkPolyDataConnectivityFilter's regions; loops and winding come from the dual graph
// (lumenDualGraph.h), so the check costs about one dual-graph build.
#ifndef lumenMeshTopology_h
#define lumenMeshTopology_h

#include "lumenDualGraph.h"
#include "lumenTriangleMesh.h"

#include <vtkType.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace mesh
{

/// One point-connected piece of a mesh's polygons.
struct MeshComponent
{
  vtkIdType Triangles = 0; ///< triangles (a polygon of n corners counts as n - 2)
  std::array<double, 6> Bounds{ { 0, 0, 0, 0, 0, 0 } }; ///< xmin, xmax, ymin, ymax, zmin, zmax
  vtkIdType FirstPoint = -1;                            ///< its smallest point id
};

/// What DescribeTopology found.
struct MeshTopology
{
  std::vector<MeshComponent> Components; ///< largest (most triangles) first
  /// Per point: its component's index in Components, or -1 for a point no polygon uses.
  std::vector<std::int32_t> PointComponent;
  std::vector<vtkIdType> BoundaryLoops; ///< edges of each loop of boundary edges, largest first
  vtkIdType BoundaryEdges = 0;          ///< edges of one triangle
  vtkIdType InconsistentEdges = 0;      ///< edges of two triangles that traverse it the same way
};

/// The topology of the mesh's polygons (polygons of more than three corners are split in a fan;
/// vertices, lines and strips are ignored). An empty mesh gives no component.
MeshTopology DescribeTopology(vtkPolyData* mesh);

/// The components alone (Components and PointComponent; no loops, no winding): no dual graph,
/// about a third of DescribeTopology's time, for choosing a component.
MeshTopology DescribeComponents(vtkPolyData* mesh);

/// The same on triangles of `mesh` (its points) and their dual graph, built by the caller (the
/// surface check builds it anyway): the components, loops and winding then cost one more pass.
MeshTopology DescribeTopology(
  vtkPolyData* mesh, const TriangleMesh& triangles, const DualGraph& graph);

/// One line "<name>: 2 components (largest first: 1968 triangles in [x] x [y] x [z] mm, ...),
/// 1 hole (a boundary loop of 24 edges), 3 edges where neighbouring triangles are wound
/// inconsistently (...)" naming what is not one closed consistently wound piece, or "" when the
/// mesh is one. At most five components and eight loops are listed; the rest are summed.
std::string TopologyWarning(const MeshTopology& topology, const std::string& name);

/// DescribeTopology and TopologyWarning, the warning (if any) sent to lumen::log::Warning and
/// returned. For every command that reads a surface mesh.
std::string CheckTopology(vtkPolyData* mesh, const std::string& name);

} // namespace mesh
} // namespace lumen

#endif
