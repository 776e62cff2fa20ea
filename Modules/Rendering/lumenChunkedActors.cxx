#include "lumenChunkedActors.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkShaderProperty.h>

#include <algorithm>
#include <array>

namespace lumen
{
namespace rendering
{

namespace
{

struct Centroid
{
  std::array<double, 3> X;
  vtkIdType Cell;
};

void Split(std::vector<Centroid>::iterator begin, std::vector<Centroid>::iterator end,
  int trianglesPerChunk, std::vector<std::pair<size_t, size_t>>& ranges, size_t offset)
{
  const auto count = static_cast<size_t>(end - begin);
  if (count <= static_cast<size_t>(trianglesPerChunk))
  {
    ranges.emplace_back(offset, offset + count);
    return;
  }
  std::array<double, 3> low{ 1e300, 1e300, 1e300 }, high{ -1e300, -1e300, -1e300 };
  for (auto it = begin; it != end; ++it)
  {
    for (int a = 0; a < 3; ++a)
    {
      low[a] = std::min(low[a], it->X[a]);
      high[a] = std::max(high[a], it->X[a]);
    }
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
  {
    axis = high[a] - low[a] > high[axis] - low[axis] ? a : axis;
  }
  const auto middle = begin + static_cast<std::ptrdiff_t>(count / 2);
  std::nth_element(begin, middle, end,
    [axis](const Centroid& a, const Centroid& b)
    { return a.X[axis] != b.X[axis] ? a.X[axis] < b.X[axis] : a.Cell < b.Cell; });
  Split(begin, middle, trianglesPerChunk, ranges, offset);
  Split(middle, end, trianglesPerChunk, ranges, offset + count / 2);
}

} // namespace

std::vector<vtkSmartPointer<vtkPolyData>> SplitIntoChunks(vtkPolyData* mesh, int trianglesPerChunk)
{
  if (trianglesPerChunk < 1)
  {
    throw ParameterError("triangles_per_chunk", "must be at least 1");
  }
  std::vector<Centroid> centroids;
  centroids.reserve(static_cast<size_t>(mesh->GetNumberOfPolys()));
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  const vtkIdType firstPoly =
    mesh->GetNumberOfVerts() + mesh->GetNumberOfLines(); // cell ids: verts, lines, polys
  vtkIdType cell = firstPoly;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell)
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    Centroid c{ { 0.0, 0.0, 0.0 }, cell };
    for (vtkIdType k = 0; k < size; ++k)
    {
      double x[3];
      mesh->GetPoint(ids[k], x);
      for (int a = 0; a < 3; ++a)
      {
        c.X[a] += x[a] / size;
      }
    }
    centroids.push_back(c);
  }
  std::vector<std::pair<size_t, size_t>> ranges;
  Split(centroids.begin(), centroids.end(), trianglesPerChunk, ranges, 0);
  std::vector<vtkSmartPointer<vtkPolyData>> chunks;
  mesh->BuildCells();
  for (const auto& [begin, end] : ranges)
  {
    vtkNew<vtkIdList> cells;
    std::vector<vtkIdType> sorted;
    for (size_t i = begin; i < end; ++i)
    {
      sorted.push_back(centroids[i].Cell);
    }
    std::sort(sorted.begin(), sorted.end()); // keep the input's order within a chunk
    for (vtkIdType id : sorted)
    {
      cells->InsertNextId(id);
    }
    auto chunk = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    points->SetDataType(mesh->GetPoints()->GetDataType());
    chunk->SetPoints(points);
    chunk->AllocateEstimate(cells->GetNumberOfIds(), 3);
    chunk->GetPointData()->CopyAllocate(mesh->GetPointData());
    chunk->CopyCells(mesh, cells);
    chunks.push_back(chunk);
  }
  return chunks;
}

std::vector<vtkSmartPointer<vtkActor>> ChunkActor(vtkActor* actor, int trianglesPerChunk)
{
  auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
  auto* mesh = mapper ? vtkPolyData::SafeDownCast(mapper->GetInput()) : nullptr;
  if (!mesh || mesh->GetNumberOfPolys() <= trianglesPerChunk)
  {
    return { actor };
  }
  std::vector<vtkSmartPointer<vtkActor>> actors;
  for (const auto& chunk : SplitIntoChunks(mesh, trianglesPerChunk))
  {
    vtkNew<vtkPolyDataMapper> part;
    part->SetInputData(chunk);
    part->SetScalarVisibility(mapper->GetScalarVisibility());
    double factor = 0.0, units = 0.0;
    mapper->GetRelativeCoincidentTopologyPolygonOffsetParameters(factor, units);
    part->SetRelativeCoincidentTopologyPolygonOffsetParameters(factor, units);
    auto* from = vtkOpenGLPolyDataMapper::SafeDownCast(mapper);
    auto* to = vtkOpenGLPolyDataMapper::SafeDownCast(part.Get());
    if (from && to)
    {
      to->SetVBOShiftScaleMethod(from->GetVBOShiftScaleMethod());
    }
    auto piece = vtkSmartPointer<vtkActor>::New();
    piece->SetMapper(part);
    piece->SetProperty(actor->GetProperty());
    piece->SetTexture(actor->GetTexture());
    if (actor->GetShaderProperty())
    {
      piece->SetShaderProperty(actor->GetShaderProperty());
    }
    actors.push_back(piece);
  }
  return actors;
}

} // namespace rendering
} // namespace lumen
