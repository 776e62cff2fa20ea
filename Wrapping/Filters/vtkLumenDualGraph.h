// vtkLumenDualGraph: the dual graph of a triangle mesh (lumen::mesh::BuildDualGraph, the 2013
// report's Algorithm 1, §4.3: one node per triangle, one edge per pair of triangles sharing a
// mesh edge), which the lapped texture grows its patches over and the slice centroids trace
// their contours through. The output is the input (shallow copy) with cell data "EdgeNeighbors":
// three components per triangle, component k the triangle (its index among the polys) across
// edge k (corners k and (k + 1) % 3), -1 across a boundary edge, -2 across a non-manifold one.
// Vertices, lines and strips get -1 in every component.
//
// Error policy: an empty input gives an empty output; a polygon that is not a triangle is an
// error (vtkErrorMacro, the request fails). Degenerate triangles (a repeated vertex) have no
// neighbours and are counted. Progress after each pass over the mesh; SetAbortExecute(1) leaves
// an empty output.
#ifndef vtkLumenDualGraph_h
#define vtkLumenDualGraph_h

#include "vtkLumenFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <atomic>
#include <memory>

class VTKLUMENFILTERS_EXPORT vtkLumenDualGraph : public vtkPolyDataAlgorithm
{
public:
  static vtkLumenDualGraph* New();
  vtkTypeMacro(vtkLumenDualGraph, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// After an update: edges of one triangle, of three or more, and triangles with a repeated
  /// vertex.
  vtkIdType GetNumberOfBoundaryEdges() const { return this->BoundaryEdges; }
  vtkIdType GetNumberOfNonManifoldEdges() const { return this->NonManifoldEdges; }
  vtkIdType GetNumberOfDegenerateTriangles() const { return this->DegenerateTriangles; }

  /// Also cancels a running build (its lumen::Progress), from any thread.
  void SetAbortExecute(vtkTypeBool abort) override;

protected:
  vtkLumenDualGraph();
  ~vtkLumenDualGraph() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkIdType BoundaryEdges = 0;
  vtkIdType NonManifoldEdges = 0;
  vtkIdType DegenerateTriangles = 0;
  std::shared_ptr<std::atomic<bool>> Cancel;

private:
  vtkLumenDualGraph(const vtkLumenDualGraph&) = delete;
  void operator=(const vtkLumenDualGraph&) = delete;
};

#endif
