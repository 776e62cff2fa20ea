#include "vtkLumenDualGraph.h"

#include "vtkLumenStageSupport.h"

#include "lumenDualGraph.h"
#include "lumenError.h"
#include "lumenTriangleMesh.h"

#include <vtkCellData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <vector>

vtkStandardNewMacro(vtkLumenDualGraph);

vtkLumenDualGraph::vtkLumenDualGraph()
  : Cancel(std::make_shared<std::atomic<bool>>(false))
{
}

void vtkLumenDualGraph::SetAbortExecute(vtkTypeBool abort)
{
  this->Cancel->store(abort != 0);
  this->Superclass::SetAbortExecute(abort);
}

int vtkLumenDualGraph::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  output->Initialize();
  this->BoundaryEdges = this->NonManifoldEdges = this->DegenerateTriangles = 0;
  if (!input || input->GetNumberOfCells() == 0)
  {
    return 1;
  }
  lumen::mesh::DualGraph graph;
  try
  {
    const lumen::Progress progress = lumen::vtkwrap::AlgorithmProgress(this, this->Cancel);
    std::vector<vtkIdType> storage;
    const lumen::mesh::TriangleMesh mesh =
      lumen::mesh::ViewTriangles(input, storage, progress.Sub(0.0, 0.3));
    graph = lumen::mesh::BuildDualGraph(mesh, progress.Sub(0.3, 0.9));
  }
  catch (const lumen::CancelledError&)
  {
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  // Cell order in a vtkPolyData: vertices, lines, polys, strips.
  const vtkIdType first = input->GetNumberOfVerts() + input->GetNumberOfLines();
  const vtkIdType triangles = input->GetNumberOfPolys();
  vtkNew<vtkIntArray> neighbors;
  neighbors->SetName("EdgeNeighbors");
  neighbors->SetNumberOfComponents(3);
  neighbors->SetNumberOfTuples(input->GetNumberOfCells());
  neighbors->Fill(lumen::mesh::BoundaryEdge);
  for (vtkIdType t = 0; t < triangles; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      neighbors->SetTypedComponent(first + t, k, graph.EdgeNeighbor[3 * t + k]);
    }
  }
  output->ShallowCopy(input);
  output->GetCellData()->AddArray(neighbors);
  this->BoundaryEdges = static_cast<vtkIdType>(graph.BoundaryEdges.size());
  this->NonManifoldEdges = static_cast<vtkIdType>(graph.NonManifoldEdges.size());
  this->DegenerateTriangles = static_cast<vtkIdType>(graph.DegenerateTriangles.size());
  this->UpdateProgress(1.0);
  return 1;
}

void vtkLumenDualGraph::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BoundaryEdges: " << this->BoundaryEdges << "\n";
  os << indent << "NonManifoldEdges: " << this->NonManifoldEdges << "\n";
  os << indent << "DegenerateTriangles: " << this->DegenerateTriangles << "\n";
}
