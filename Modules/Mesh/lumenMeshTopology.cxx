#include "lumenMeshTopology.h"

#include "lumenDualGraph.h"
#include "lumenLog.h"
#include "lumenTriangleMesh.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace lumen
{
namespace mesh
{
namespace
{

/// Union-find over ids with path halving; the root of a set is its smallest id.
class DisjointSets
{
public:
  explicit DisjointSets(size_t n)
    : Parent(n)
  {
    std::iota(this->Parent.begin(), this->Parent.end(), 0);
  }
  std::int32_t Find(std::int32_t i)
  {
    while (this->Parent[i] != i)
    {
      this->Parent[i] = this->Parent[this->Parent[i]];
      i = this->Parent[i];
    }
    return i;
  }
  void Join(std::int32_t a, std::int32_t b)
  {
    a = this->Find(a);
    b = this->Find(b);
    if (a != b)
    {
      this->Parent[std::max(a, b)] = std::min(a, b);
    }
  }

private:
  std::vector<std::int32_t> Parent;
};

/// The polygons as triangles: the polydata's own connectivity when they all are triangles,
/// otherwise each polygon split in a fan into `storage`.
TriangleMesh Triangles(vtkPolyData* mesh, std::vector<vtkIdType>& storage)
{
  vtkCellArray* polys = mesh->GetPolys();
  const vtkIdType nc = polys ? polys->GetNumberOfCells() : 0;
  if (nc == 0 || polys->GetNumberOfConnectivityIds() == 3 * nc)
  {
    try
    {
      return ViewTriangles(mesh, storage);
    }
    catch (const std::exception&)
    {
      // Sizes 2 and 4 that add up to 3 per cell: split below.
    }
  }
  storage.clear();
  vtkIdType size = 0;
  const vtkIdType* ids = nullptr;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    polys->GetCellAtId(c, size, ids);
    for (vtkIdType k = 1; k + 1 < size; ++k)
    {
      storage.insert(storage.end(), { ids[0], ids[k], ids[k + 1] });
    }
  }
  TriangleMesh view;
  view.Connectivity = storage.data();
  view.NumberOfTriangles = static_cast<vtkIdType>(storage.size() / 3);
  view.NumberOfPoints = mesh->GetNumberOfPoints();
  return view;
}

/// The point-connected components, largest first, with their bounds.
void LabelComponents(vtkPolyData* mesh, const TriangleMesh& view, MeshTopology& topology)
{
  const vtkIdType np = view.NumberOfPoints;
  DisjointSets sets(static_cast<size_t>(np));
  std::vector<char> used(static_cast<size_t>(np), 0);
  const vtkIdType* c = view.Connectivity;
  for (vtkIdType t = 0; t < view.NumberOfTriangles; ++t, c += 3)
  {
    sets.Join(static_cast<std::int32_t>(c[0]), static_cast<std::int32_t>(c[1]));
    sets.Join(static_cast<std::int32_t>(c[0]), static_cast<std::int32_t>(c[2]));
    used[c[0]] = used[c[1]] = used[c[2]] = 1;
  }
  // Roots in increasing id order, so that the numbering does not depend on the union order.
  std::vector<std::int32_t>& label = topology.PointComponent;
  label.assign(static_cast<size_t>(np), -1);
  std::vector<MeshComponent> components;
  vtkDataArray* coordinates = mesh->GetPoints()->GetData();
  auto* doubles = vtkDoubleArray::FastDownCast(coordinates);
  auto* floats = vtkFloatArray::FastDownCast(coordinates);
  double p[3];
  for (vtkIdType i = 0; i < np; ++i)
  {
    if (!used[i])
    {
      continue;
    }
    const std::int32_t root = sets.Find(static_cast<std::int32_t>(i));
    if (doubles)
    {
      const double* x = doubles->GetPointer(3 * i);
      p[0] = x[0], p[1] = x[1], p[2] = x[2];
    }
    else if (floats)
    {
      const float* x = floats->GetPointer(3 * i);
      p[0] = x[0], p[1] = x[1], p[2] = x[2];
    }
    else
    {
      mesh->GetPoint(i, p);
    }
    if (root == i)
    {
      label[i] = static_cast<std::int32_t>(components.size());
      components.emplace_back();
      components.back().FirstPoint = i;
      components.back().Bounds = { p[0], p[0], p[1], p[1], p[2], p[2] };
      continue;
    }
    label[i] = label[root];
    std::array<double, 6>& b = components[label[i]].Bounds;
    for (int a = 0; a < 3; ++a)
    {
      b[2 * a] = std::min(b[2 * a], p[a]);
      b[2 * a + 1] = std::max(b[2 * a + 1], p[a]);
    }
  }
  c = view.Connectivity;
  for (vtkIdType t = 0; t < view.NumberOfTriangles; ++t, c += 3)
  {
    ++components[label[c[0]]].Triangles;
  }
  std::vector<std::int32_t> order(components.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
    [&](std::int32_t a, std::int32_t b)
    { return components[a].Triangles > components[b].Triangles; });
  std::vector<std::int32_t> rank(components.size());
  for (size_t r = 0; r < order.size(); ++r)
  {
    rank[order[r]] = static_cast<std::int32_t>(r);
    topology.Components.push_back(components[order[r]]);
  }
  for (std::int32_t& l : label)
  {
    l = l < 0 ? l : rank[l];
  }
}

/// The boundary edges' loops (point-connected runs of them), largest first.
std::vector<vtkIdType> BoundaryLoops(const std::vector<MeshEdge>& edges, vtkIdType np)
{
  if (edges.empty())
  {
    return {};
  }
  DisjointSets sets(static_cast<size_t>(np));
  for (const MeshEdge& e : edges)
  {
    sets.Join(static_cast<std::int32_t>(e.U), static_cast<std::int32_t>(e.V));
  }
  std::vector<std::int32_t> roots;
  roots.reserve(edges.size());
  for (const MeshEdge& e : edges)
  {
    roots.push_back(sets.Find(static_cast<std::int32_t>(e.U)));
  }
  std::sort(roots.begin(), roots.end());
  std::vector<vtkIdType> loops;
  for (size_t i = 0; i < roots.size();)
  {
    size_t j = i;
    while (j < roots.size() && roots[j] == roots[i])
    {
      ++j;
    }
    loops.push_back(static_cast<vtkIdType>(j - i));
    i = j;
  }
  std::sort(loops.rbegin(), loops.rend());
  return loops;
}

/// Edges of two triangles that both traverse it from the same corner to the same corner.
vtkIdType InconsistentEdges(const TriangleMesh& view, const DualGraph& graph)
{
  vtkIdType count = 0;
  const vtkIdType* c = view.Connectivity;
  for (vtkIdType t = 0; t < view.NumberOfTriangles; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t n = graph.EdgeNeighbor[3 * t + k];
      if (n <= t)
      {
        continue; // a boundary or non-manifold edge, or the pair seen from its other side
      }
      const vtkIdType a = c[3 * t + k];
      const vtkIdType b = c[3 * t + (k + 1) % 3];
      for (int j = 0; j < 3; ++j)
      {
        if (c[3 * n + j] == a && c[3 * n + (j + 1) % 3] == b)
        {
          ++count;
        }
      }
    }
  }
  return count;
}

std::string Bounds(const std::array<double, 6>& b)
{
  char text[160];
  std::snprintf(text, sizeof(text), "[%.1f, %.1f] x [%.1f, %.1f] x [%.1f, %.1f] mm", b[0], b[1],
    b[2], b[3], b[4], b[5]);
  return text;
}

std::string Components(const std::vector<MeshComponent>& components)
{
  constexpr size_t listed = 5;
  std::string text = std::to_string(components.size()) + " components (largest first: ";
  for (size_t i = 0; i < components.size() && i < listed; ++i)
  {
    text += (i ? "; " : "") + std::to_string(components[i].Triangles) + " triangles in " +
      Bounds(components[i].Bounds);
  }
  if (components.size() > listed)
  {
    vtkIdType rest = 0;
    for (size_t i = listed; i < components.size(); ++i)
    {
      rest += components[i].Triangles;
    }
    text += "; and " + std::to_string(components.size() - listed) + " more of " +
      std::to_string(rest) + " triangles in all";
  }
  return text + ")";
}

std::string Loops(const std::vector<vtkIdType>& loops)
{
  constexpr size_t listed = 8;
  if (loops.size() == 1)
  {
    return "1 hole (a boundary loop of " + std::to_string(loops[0]) + " edges)";
  }
  std::string text = std::to_string(loops.size()) + " holes (boundary loops of ";
  for (size_t i = 0; i < loops.size() && i < listed; ++i)
  {
    text += (i ? ", " : "") + std::to_string(loops[i]);
  }
  if (loops.size() > listed)
  {
    vtkIdType rest = 0;
    for (size_t i = listed; i < loops.size(); ++i)
    {
      rest += loops[i];
    }
    text += " and " + std::to_string(loops.size() - listed) + " more of " + std::to_string(rest) +
      " in all";
  }
  return text + " edges)";
}

} // namespace

MeshTopology DescribeTopology(vtkPolyData* mesh)
{
  MeshTopology topology;
  if (!mesh || mesh->GetNumberOfPolys() == 0 || mesh->GetNumberOfPoints() == 0)
  {
    return topology;
  }
  std::vector<vtkIdType> storage;
  const TriangleMesh view = Triangles(mesh, storage);
  return DescribeTopology(mesh, view, BuildDualGraph(view));
}

MeshTopology DescribeComponents(vtkPolyData* mesh)
{
  MeshTopology topology;
  if (!mesh || mesh->GetNumberOfPolys() == 0 || mesh->GetNumberOfPoints() == 0)
  {
    return topology;
  }
  std::vector<vtkIdType> storage;
  LabelComponents(mesh, Triangles(mesh, storage), topology);
  return topology;
}

MeshTopology DescribeTopology(vtkPolyData* mesh, const TriangleMesh& view, const DualGraph& graph)
{
  MeshTopology topology;
  if (!mesh || view.NumberOfTriangles == 0)
  {
    return topology;
  }
  LabelComponents(mesh, view, topology);
  topology.BoundaryEdges = static_cast<vtkIdType>(graph.BoundaryEdges.size());
  topology.BoundaryLoops = BoundaryLoops(graph.BoundaryEdges, view.NumberOfPoints);
  topology.InconsistentEdges = InconsistentEdges(view, graph);
  return topology;
}

std::string TopologyWarning(const MeshTopology& topology, const std::string& name)
{
  std::vector<std::string> parts;
  if (topology.Components.size() > 1)
  {
    parts.push_back(Components(topology.Components));
  }
  if (!topology.BoundaryLoops.empty())
  {
    parts.push_back(Loops(topology.BoundaryLoops));
  }
  if (topology.InconsistentEdges > 0)
  {
    const vtkIdType n = topology.InconsistentEdges;
    parts.push_back(std::to_string(n) + (n == 1 ? " edge" : " edges") +
      " where neighbouring triangles are wound inconsistently (both traverse the edge in the "
      "same direction)");
  }
  if (parts.empty())
  {
    return std::string();
  }
  std::string text = name + ": ";
  for (size_t i = 0; i < parts.size(); ++i)
  {
    text += (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") + parts[i];
  }
  return text;
}

std::string CheckTopology(vtkPolyData* mesh, const std::string& name)
{
  const std::string warning = TopologyWarning(DescribeTopology(mesh), name);
  if (!warning.empty())
  {
    log::Warning(warning);
  }
  return warning;
}

} // namespace mesh
} // namespace lumen
