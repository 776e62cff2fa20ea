#include "lumenPathMesh.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

namespace lumen
{
namespace path
{

void ExtractTriangles(vtkPolyData* mesh, std::vector<double>& points,
  std::vector<std::array<int, 3>>& triangles, size_t& degenerate, size_t& nonTriangles)
{
  points.clear();
  triangles.clear();
  degenerate = 0;
  nonTriangles = 0;
  if (!mesh || !mesh->GetPoints())
  {
    return;
  }
  const vtkIdType n = mesh->GetNumberOfPoints();
  points.resize(3 * static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    mesh->GetPoints()->GetPoint(i, &points[3 * static_cast<size_t>(i)]);
  }
  vtkCellArray* polys = mesh->GetPolys();
  if (!polys)
  {
    return;
  }
  triangles.reserve(static_cast<size_t>(polys->GetNumberOfCells()));
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    if (size != 3)
    {
      ++nonTriangles;
    }
    for (vtkIdType k = 1; k + 1 < size; ++k)
    {
      const std::array<int, 3> t{ static_cast<int>(ids[0]), static_cast<int>(ids[k]),
        static_cast<int>(ids[k + 1]) };
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      {
        ++degenerate;
        continue;
      }
      triangles.push_back(t);
    }
  }
}

} // namespace path
} // namespace lumen
