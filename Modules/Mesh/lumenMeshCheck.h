// Checks of a surface mesh handed to a stage that needs a clean triangle surface (the path and
// the lapped texture): points that are NaN or infinite are an error; duplicate triangles (the
// same three points, in any order) and zero-area triangles (a repeated point, or three points on
// a line) are removed with a warning that counts them; non-manifold edges (three or more
// triangles on one edge) are counted and reported as a warning, since the stages can often work
// around them; a mesh of several components, with holes or wound inconsistently gets the
// warning of lumenMeshTopology.h. The issue's §5 "hostile inputs": a defect is named with its
// count, never left to surface as a confusing message from a later stage.
#ifndef lumenMeshCheck_h
#define lumenMeshCheck_h

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <string>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace mesh
{

/// What CheckSurfaceMesh found.
struct MeshCheckReport
{
  vtkIdType NaNPoints = 0;           ///< points with a NaN coordinate
  vtkIdType InfinitePoints = 0;      ///< points with an infinite (and no NaN) coordinate
  vtkIdType DuplicateTriangles = 0;  ///< removed: a triangle on the same points as an earlier one
  vtkIdType DegenerateTriangles = 0; ///< removed: zero area (a repeated point or collinear ones)
  vtkIdType NonManifoldEdges = 0;    ///< edges of three or more triangles, after the removals
  std::vector<std::string> Warnings; ///< one line each, starting with the mesh's name
};

/// Checks `mesh` (named `name` in messages, e.g. its file) and returns it with its duplicate and
/// zero-area triangles removed (the same object when there are none; cells other than triangles
/// are kept as they are). A triangle has zero area when its doubled area |(b - a) x (c - a)| is
/// at most 1e-12 times the square of its longest edge. Throws lumen::Error "<name>: N points are
/// NaN" (or infinite) when a point's coordinate is not finite, and "<name>: no triangles left
/// after removing ..." when every triangle was a duplicate or had zero area. Warnings go into
/// `report` (when given) and to the log.
vtkSmartPointer<vtkPolyData> CheckSurfaceMesh(
  vtkPolyData* mesh, const std::string& name, MeshCheckReport* report = nullptr);

/// "N edges are non-manifold (...), and on it: " when the report counted any, otherwise "": the
/// start of the message of a stage that failed on the mesh, so that it names the defect first.
std::string NonManifoldNote(const MeshCheckReport& report);

} // namespace mesh
} // namespace lumen

#endif
