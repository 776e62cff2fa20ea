// The component of a mesh of several pieces that the path runs in (lumenPath.h, PathComponent).
#include "lumenError.h"
#include "lumenMeshTopology.h"
#include "lumenPath.h"

#include <vtkCell.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>
#include <vtkStaticCellLocator.h>

#include <cstdio>

namespace lumen
{
namespace path
{
namespace
{

std::string Point(const std::array<double, 3>& p)
{
  char text[96];
  std::snprintf(text, sizeof(text), "(%.2f, %.2f, %.2f)", p[0], p[1], p[2]);
  return text;
}

std::string Describe(const mesh::MeshTopology& topology, std::int32_t c)
{
  const mesh::MeshComponent& component = topology.Components[static_cast<size_t>(c)];
  const auto& b = component.Bounds;
  char bounds[160];
  std::snprintf(bounds, sizeof(bounds), "[%.1f, %.1f] x [%.1f, %.1f] x [%.1f, %.1f] mm", b[0], b[1],
    b[2], b[3], b[4], b[5]);
  return "component " + std::to_string(c + 1) + " of " +
    std::to_string(topology.Components.size()) + " by size, " +
    std::to_string(component.Triangles) + " triangles in " + bounds;
}

} // namespace

vtkSmartPointer<vtkPolyData> PathComponent(
  vtkPolyData* surface, const PathParameters& parameters, std::string& note)
{
  note.clear();
  const mesh::MeshTopology topology = mesh::DescribeComponents(surface);
  if (topology.Components.size() < 2)
  {
    return surface;
  }
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(surface);
  locator->BuildLocator();
  // The component whose wall comes nearest the point: the one whose lumen holds it.
  const auto nearest = [&](const std::array<double, 3>& p)
  {
    double closest[3], d2 = 0.0;
    vtkIdType cell = -1;
    int sub = 0;
    locator->FindClosestPoint(p.data(), closest, cell, sub, d2);
    vtkNew<vtkIdList> ids;
    surface->GetCellPoints(cell, ids);
    return topology.PointComponent[static_cast<size_t>(ids->GetId(0))];
  };
  std::int32_t chosen = 0;
  std::string why = "the largest (no start or end was given)";
  if (parameters.Start || parameters.End)
  {
    const std::int32_t start = parameters.Start ? nearest(*parameters.Start) : -1;
    const std::int32_t end = parameters.End ? nearest(*parameters.End) : -1;
    if (start >= 0 && end >= 0 && start != end)
    {
      throw lumen::Error("path: the start point " + Point(*parameters.Start) + " is in " +
        Describe(topology, start) + ", the end point " + Point(*parameters.End) + " in " +
        Describe(topology, end) + "; a path cannot join separate pieces of the mesh");
    }
    chosen = start >= 0 ? start : end;
    why = start >= 0 ? "the one that holds the start point " + Point(*parameters.Start)
                     : "the one that holds the end point " + Point(*parameters.End);
  }
  else if (parameters.Seed)
  {
    chosen = nearest(*parameters.Seed);
    why = "the one that holds the seed " + Point(*parameters.Seed);
  }
  vtkNew<vtkPolyDataConnectivityFilter> connectivity;
  connectivity->SetInputData(surface);
  connectivity->SetExtractionModeToPointSeededRegions();
  connectivity->AddSeed(topology.Components[static_cast<size_t>(chosen)].FirstPoint);
  connectivity->ColorRegionsOff();
  connectivity->Update();
  vtkSmartPointer<vtkPolyData> part = connectivity->GetOutput();
  note = "the mesh has " + std::to_string(topology.Components.size()) +
    " components; the path runs in " + why + ": " + Describe(topology, chosen);
  return part;
}

} // namespace path
} // namespace lumen
