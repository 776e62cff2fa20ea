// A view of a mesh's triangles as plain arrays, for the numerical cores of the Path and Texture
// stages (the dual graph, the slice contours, the lapped texture mapping).
#ifndef lumenTriangleMesh_h
#define lumenTriangleMesh_h

#include "lumenProgress.h"

#include <vtkType.h>

#include <vector>

class vtkPolyData;

namespace lumen
{
namespace mesh
{

/// Triangles as three vertex ids each (Connectivity has 3 * NumberOfTriangles entries).
struct TriangleMesh
{
  const vtkIdType* Connectivity = nullptr;
  vtkIdType NumberOfTriangles = 0;
  vtkIdType NumberOfPoints = 0;
};

/// The triangles (polys) of a polydata as a TriangleMesh. Throws lumen::Error when a polygon is
/// not a triangle. The view points into the polydata's own 64-bit connectivity when it has one,
/// otherwise into `storage`; it is valid while both live. Reports progress every 65,536
/// polygons checked (throwing lumen::CancelledError once `progress` is cancelled).
TriangleMesh ViewTriangles(
  vtkPolyData* mesh, std::vector<vtkIdType>& storage, const Progress& progress = Progress());

} // namespace mesh
} // namespace lumen

#endif
