#include "lumenPathMesh.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cstddef>
#include <memory>

namespace lumen
{
namespace path
{

namespace
{
/// Loops over millions of items report every this many (a few milliseconds of work).
constexpr size_t ReportEvery = size_t(1) << 18;
} // namespace

void ExtractTriangles(vtkPolyData* mesh, std::vector<double>& points,
  std::vector<std::array<int, 3>>& triangles, size_t& degenerate, size_t& nonTriangles,
  const Progress& progress)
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
  // Reserved, not resized: the loop touches the memory first, and reports while it does.
  points.reserve(3 * static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (static_cast<size_t>(i) % ReportEvery == 0)
    {
      progress.Report(0.2 * i / n);
    }
    double x[3];
    mesh->GetPoints()->GetPoint(i, x);
    points.insert(points.end(), x, x + 3);
  }
  vtkCellArray* polys = mesh->GetPolys();
  if (!polys)
  {
    return;
  }
  const size_t cells = static_cast<size_t>(polys->GetNumberOfCells());
  triangles.reserve(cells);
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  size_t cell = 0;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell)
  {
    if (cell % ReportEvery == 0)
    {
      progress.Report(0.2 + 0.8 * cell / cells);
    }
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
  size_t& boundary, size_t& nonManifold, const Progress& progress)
{
  boundary = 0;
  nonManifold = 0;
  std::vector<size_t> start(vertices + 2, 0);
  const auto valid = [vertices](int a, int b)
  {
    return a >= 0 && b >= 0 && static_cast<size_t>(a) < vertices &&
      static_cast<size_t>(b) < vertices;
  };
  const double count = static_cast<double>(triangles.size());
  for (size_t i = 0; i < triangles.size(); ++i)
  {
    if (i % ReportEvery == 0)
    {
      progress.Report(0.3 * i / count);
    }
    const auto& t = triangles[i];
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
  // Not zeroed: every entry is written below, and zeroing 3 ints per triangle costs as much as
  // the loop that writes them (which reports progress).
  const std::unique_ptr<int[]> higher(new int[start.back()]);
  for (size_t i = 0; i < triangles.size(); ++i)
  {
    if (i % ReportEvery == 0)
    {
      progress.Report(0.3 + 0.3 * i / count);
    }
    const auto& t = triangles[i];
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
    if (v % ReportEvery == 0)
    {
      progress.Report(0.6 + 0.4 * v / vertices);
    }
    int* const begin = higher.get() + start[v];
    int* const end = higher.get() + start[v + 1];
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

void WriteCentroids(const std::vector<SliceCentroid>& centroids, vtkPolyData* output)
{
  vtkNew<vtkPoints> outPoints;
  outPoints->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> normals;
  normals->SetName("Normal");
  normals->SetNumberOfComponents(3);
  vtkNew<vtkDoubleArray> areas;
  areas->SetName("Area");
  vtkNew<vtkDoubleArray> perimeters;
  perimeters->SetName("Perimeter");
  vtkNew<vtkDoubleArray> radii;
  radii->SetName("EquivalentRadius");
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(static_cast<vtkIdType>(centroids.size()));
  for (const auto& c : centroids)
  {
    const vtkIdType id = outPoints->InsertNextPoint(c.Point.data());
    normals->InsertNextTuple(c.Normal.data());
    areas->InsertNextValue(c.Area);
    perimeters->InsertNextValue(c.Perimeter);
    radii->InsertNextValue(c.EquivalentRadius);
    lines->InsertCellPoint(id);
  }
  output->SetPoints(outPoints);
  if (!centroids.empty())
  {
    output->SetLines(lines);
  }
  output->GetPointData()->AddArray(normals);
  output->GetPointData()->AddArray(areas);
  output->GetPointData()->AddArray(perimeters);
  output->GetPointData()->AddArray(radii);
}

} // namespace path
} // namespace lumen
