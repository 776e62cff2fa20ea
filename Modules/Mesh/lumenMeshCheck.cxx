#include "lumenMeshCheck.h"

#include "lumenDualGraph.h"
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenMeshTopology.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace lumen
{
namespace mesh
{
namespace
{

std::string Count(vtkIdType n, const char* one, const char* many)
{
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

void CountNonFinitePoints(vtkPolyData* mesh, MeshCheckReport& report)
{
  double p[3];
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    mesh->GetPoint(i, p);
    if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2]))
    {
      ++report.NaNPoints;
    }
    else if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      ++report.InfinitePoints;
    }
  }
}

bool ZeroArea(vtkPolyData* mesh, const vtkIdType* ids)
{
  if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2])
  {
    return true;
  }
  double a[3], b[3], c[3];
  mesh->GetPoint(ids[0], a);
  mesh->GetPoint(ids[1], b);
  mesh->GetPoint(ids[2], c);
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { c[0] - b[0], c[1] - b[1], c[2] - b[2] };
  const double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
    u[0] * v[1] - u[1] * v[0] };
  const double cross = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const double longest = std::max({ u[0] * u[0] + u[1] * u[1] + u[2] * u[2],
    v[0] * v[0] + v[1] * v[1] + v[2] * v[2], w[0] * w[0] + w[1] * w[1] + w[2] * w[2] });
  return cross <= 1e-12 * longest;
}

/// Marks the polygons to remove (zero-area triangles, then triangles on the same points as an
/// earlier one) and counts them in `report`.
std::vector<char> TrianglesToRemove(vtkPolyData* mesh, MeshCheckReport& report)
{
  vtkCellArray* polys = mesh->GetPolys();
  const vtkIdType n = polys ? polys->GetNumberOfCells() : 0;
  std::vector<char> remove(static_cast<size_t>(n), 0);
  std::vector<std::pair<std::array<vtkIdType, 3>, vtkIdType>> keys;
  keys.reserve(static_cast<size_t>(n));
  for (vtkIdType c = 0; c < n; ++c)
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    polys->GetCellAtId(c, size, ids);
    if (size != 3)
    {
      continue;
    }
    if (ZeroArea(mesh, ids))
    {
      remove[c] = 1;
      ++report.DegenerateTriangles;
      continue;
    }
    std::array<vtkIdType, 3> key{ ids[0], ids[1], ids[2] };
    std::sort(key.begin(), key.end());
    keys.emplace_back(key, c);
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
  {
    if (keys[i].first == keys[i - 1].first)
    {
      remove[keys[i].second] = 1; // the later one of the pair: the first stays
      ++report.DuplicateTriangles;
    }
  }
  return remove;
}

/// The mesh without the marked polygons, its cell data following its cells.
vtkSmartPointer<vtkPolyData> WithoutPolygons(vtkPolyData* mesh, const std::vector<char>& remove)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(mesh->GetPoints());
  out->GetPointData()->ShallowCopy(mesh->GetPointData());
  out->GetFieldData()->ShallowCopy(mesh->GetFieldData());
  out->SetVerts(mesh->GetVerts());
  out->SetLines(mesh->GetLines());
  out->SetStrips(mesh->GetStrips());
  vtkCellArray* polys = mesh->GetPolys();
  vtkNew<vtkCellArray> kept;
  vtkNew<vtkIdList> ids;
  const vtkIdType before = mesh->GetNumberOfVerts() + mesh->GetNumberOfLines();
  const vtkIdType strips = mesh->GetNumberOfStrips();
  vtkCellData* inData = mesh->GetCellData();
  vtkCellData* outData = out->GetCellData();
  outData->CopyAllocate(inData, mesh->GetNumberOfCells());
  vtkIdType next = 0;
  for (vtkIdType c = 0; c < before; ++c)
  {
    outData->CopyData(inData, c, next++);
  }
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    if (!remove[c])
    {
      polys->GetCellAtId(c, ids);
      kept->InsertNextCell(ids);
      outData->CopyData(inData, before + c, next++);
    }
  }
  for (vtkIdType s = 0; s < strips; ++s)
  {
    outData->CopyData(inData, before + polys->GetNumberOfCells() + s, next++);
  }
  out->SetPolys(kept);
  outData->Squeeze();
  return out;
}

/// The triangles of the mesh's polygons (other polygons left out) and their dual graph.
DualGraph TriangleGraph(vtkPolyData* mesh, std::vector<vtkIdType>& triangles, TriangleMesh& view)
{
  vtkCellArray* polys = mesh->GetPolys();
  if (polys && polys->GetNumberOfConnectivityIds() == 3 * polys->GetNumberOfCells())
  {
    try
    {
      view = ViewTriangles(mesh, triangles); // no copy when they all are triangles
      return BuildDualGraph(view);
    }
    catch (const Error&)
    {
      // Polygons of other sizes that add up to three corners each: the loop below.
    }
  }
  triangles.clear();
  for (vtkIdType c = 0; polys && c < polys->GetNumberOfCells(); ++c)
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    polys->GetCellAtId(c, size, ids);
    if (size == 3)
    {
      triangles.insert(triangles.end(), ids, ids + 3);
    }
  }
  view.Connectivity = triangles.data();
  view.NumberOfTriangles = static_cast<vtkIdType>(triangles.size() / 3);
  view.NumberOfPoints = mesh->GetNumberOfPoints();
  return BuildDualGraph(view);
}

} // namespace

vtkSmartPointer<vtkPolyData> CheckSurfaceMesh(
  vtkPolyData* mesh, const std::string& name, MeshCheckReport* result)
{
  MeshCheckReport report;
  vtkSmartPointer<vtkPolyData> out = mesh;
  if (!mesh || mesh->GetNumberOfPoints() == 0)
  {
    return out;
  }
  CountNonFinitePoints(mesh, report);
  if (report.NaNPoints > 0 || report.InfinitePoints > 0)
  {
    const std::string nan = Count(report.NaNPoints, "point is NaN", "points are NaN");
    const std::string inf =
      Count(report.InfinitePoints, "point is infinite", "points are infinite");
    throw Error(name + ": " +
      (report.InfinitePoints == 0 ? nan
          : report.NaNPoints == 0 ? inf
                                  : nan + " and " + inf) +
      " (of " + std::to_string(mesh->GetNumberOfPoints()) + "); a surface needs finite points");
  }
  const std::vector<char> remove = TrianglesToRemove(mesh, report);
  if (report.DuplicateTriangles + report.DegenerateTriangles > 0)
  {
    out = WithoutPolygons(mesh, remove);
    const vtkIdType left = out->GetNumberOfPolys();
    if (left == 0)
    {
      throw Error(name + ": no triangles left after removing " +
        Count(report.DuplicateTriangles, "duplicate", "duplicates") + " and " +
        Count(report.DegenerateTriangles, "zero-area triangle", "zero-area triangles"));
    }
    if (report.DuplicateTriangles > 0)
    {
      report.Warnings.push_back(name + ": removed " +
        Count(report.DuplicateTriangles, "duplicate triangle", "duplicate triangles") +
        " (on the same three points as another)");
    }
    if (report.DegenerateTriangles > 0)
    {
      report.Warnings.push_back(name + ": removed " +
        Count(report.DegenerateTriangles, "zero-area triangle", "zero-area triangles") +
        " (a repeated point or three points on a line)");
    }
  }
  std::vector<vtkIdType> triangles;
  TriangleMesh view;
  const DualGraph graph = TriangleGraph(out, triangles, view);
  report.NonManifoldEdges = static_cast<vtkIdType>(graph.NonManifoldEdges.size());
  if (report.NonManifoldEdges > 0)
  {
    report.Warnings.push_back(name + ": " +
      Count(report.NonManifoldEdges, "edge is non-manifold", "edges are non-manifold") +
      " (three or more triangles on one edge)");
  }
  const std::string topology = TopologyWarning(DescribeTopology(out, view, graph), name);
  if (!topology.empty())
  {
    report.Warnings.push_back(topology);
  }
  for (const std::string& warning : report.Warnings)
  {
    log::Warning(warning);
  }
  if (result)
  {
    *result = report;
  }
  return out;
}

std::string NonManifoldNote(const MeshCheckReport& report)
{
  if (report.NonManifoldEdges == 0)
  {
    return std::string();
  }
  return Count(report.NonManifoldEdges, "edge is non-manifold", "edges are non-manifold") +
    " (three or more triangles on one edge; repair the mesh), and on it: ";
}

} // namespace mesh
} // namespace lumen
