// Hands a vtkPolyData's triangles to the plain-array maths of the Path module.
#ifndef lumenPathMesh_h
#define lumenPathMesh_h

#include "lumenCentroids.h"
#include "lumenProgress.h"

#include <array>
#include <cstddef>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace path
{

/// Copies the mesh's points (xyz triples) and its polygons as triangles (polygons with more
/// than three vertices are split as fans). Triangles that repeat a vertex are dropped and
/// counted in `degenerate`; `nonTriangles` counts polygons that were not triangles. Reports
/// progress every 2^18 points and cells (CancelledError when cancelled).
void ExtractTriangles(vtkPolyData* mesh, std::vector<double>& points,
  std::vector<std::array<int, 3>>& triangles, size_t& degenerate, size_t& nonTriangles,
  const Progress& progress = {});

/// Counts the mesh's edges used by one triangle only (`boundary`: the mesh is open there) and by
/// more than two (`nonManifold`). Linear in the number of triangles (a counting sort of the edges
/// by their lower vertex id). Reports progress every 2^18 triangles and vertices.
void CountEdgeUses(const std::vector<std::array<int, 3>>& triangles, size_t vertices,
  size_t& boundary, size_t& nonManifold, const Progress& progress = {});

/// The centroids as points joined by one polyline, with point data "Normal", "Area",
/// "Perimeter" and "EquivalentRadius" (the output of vtkLumenSliceCentroids).
void WriteCentroids(const std::vector<SliceCentroid>& centroids, vtkPolyData* output);

} // namespace path
} // namespace lumen

#endif
