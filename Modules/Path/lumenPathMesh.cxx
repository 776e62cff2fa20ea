#include "lumenPathMesh.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cstddef>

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

void CountEdgeUses(const std::vector<std::array<int, 3>>& triangles, size_t vertices,
  size_t& boundary, size_t& nonManifold)
{
  boundary = 0;
  nonManifold = 0;
  std::vector<size_t> start(vertices + 2, 0);
  const auto valid = [vertices](int a, int b)
  {
    return a >= 0 && b >= 0 && static_cast<size_t>(a) < vertices &&
      static_cast<size_t>(b) < vertices;
  };
  for (const auto& t : triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      if (valid(a, b))
      {
        ++start[static_cast<size_t>(std::min(a, b)) + 2];
      }
    }
  }
  for (size_t v = 2; v < start.size(); ++v)
  {
    start[v] += start[v - 1];
  }
  std::vector<int> higher(start.back());
  for (const auto& t : triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      if (valid(a, b))
      {
        higher[start[static_cast<size_t>(std::min(a, b)) + 1]++] = std::max(a, b);
      }
    }
  }
  for (size_t v = 0; v < vertices; ++v)
  {
    const auto begin = higher.begin() + static_cast<std::ptrdiff_t>(start[v]);
    const auto end = higher.begin() + static_cast<std::ptrdiff_t>(start[v + 1]);
    std::sort(begin, end);
    for (auto i = begin; i != end;)
    {
      auto j = i;
      while (j != end && *j == *i)
      {
        ++j;
      }
      boundary += j - i == 1;
      nonManifold += j - i > 2;
      i = j;
    }
  }
}

} // namespace path
} // namespace lumen
