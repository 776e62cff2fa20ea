#include "lumenTriangleMesh.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>

#include <string>

namespace lumen
{
namespace mesh
{

TriangleMesh ViewTriangles(
  vtkPolyData* mesh, std::vector<vtkIdType>& storage, const Progress& progress)
{
  TriangleMesh view;
  if (!mesh)
  {
    return view;
  }
  view.NumberOfPoints = mesh->GetNumberOfPoints();
  vtkCellArray* polys = mesh->GetPolys();
  if (!polys || polys->GetNumberOfCells() == 0)
  {
    return view;
  }
  const vtkIdType nc = polys->GetNumberOfCells();
  if (polys->GetNumberOfConnectivityIds() != 3 * nc)
  {
    throw lumen::Error("mesh has polygons that are not triangles (triangulate it first)");
  }
  for (vtkIdType c = 0; c < nc; ++c)
  {
    if (c % 65536 == 0)
    {
      progress.Report(static_cast<double>(c) / static_cast<double>(nc));
    }
    if (polys->GetCellSize(c) != 3)
    {
      throw lumen::Error(
        "mesh polygon " + std::to_string(c) + " is not a triangle (triangulate it first)");
    }
  }
  progress.Report(1.0);
  view.NumberOfTriangles = nc;
  if (polys->IsStorage64Bit() && sizeof(vtkIdType) == 8)
  {
    view.Connectivity =
      reinterpret_cast<const vtkIdType*>(polys->GetConnectivityArray64()->GetPointer(0));
  }
  else
  {
    storage.resize(3 * nc);
    for (vtkIdType i = 0; i < 3 * nc; ++i)
    {
      storage[i] = polys->GetConnectivityArray()->GetComponent(i, 0);
    }
    view.Connectivity = storage.data();
  }
  return view;
}

} // namespace mesh
} // namespace lumen
