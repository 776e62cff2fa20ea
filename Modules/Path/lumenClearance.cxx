#include "lumenClearance.h"

#include "lumenError.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkReverseSense.h>
#include <vtkTriangleFilter.h>

namespace lumen
{
namespace path
{

LumenClearance::LumenClearance(vtkPolyData* surface)
{
  if (!surface || surface->GetNumberOfPolys() == 0)
  {
    throw lumen::Error("clearance: the lumen surface has no triangles");
  }
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputData(surface);
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputConnection(triangles->GetOutputPort());
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->ComputePointNormalsOff();
  normals->Update();
  this->Surface = normals->GetOutput();
  // Consistent is not yet outward: the enclosed (signed) volume tells which way they point.
  double volume = 0.0;
  vtkPoints* points = this->Surface->GetPoints();
  vtkCellArray* polys = this->Surface->GetPolys();
  vtkIdType size = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(size, ids);)
  {
    if (size != 3)
    {
      continue;
    }
    double a[3];
    double b[3];
    double c[3];
    points->GetPoint(ids[0], a);
    points->GetPoint(ids[1], b);
    points->GetPoint(ids[2], c);
    volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
      a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  if (volume < 0.0)
  {
    vtkNew<vtkReverseSense> reverse;
    reverse->SetInputData(this->Surface);
    reverse->ReverseCellsOn();
    reverse->ReverseNormalsOff();
    reverse->Update();
    this->Surface = reverse->GetOutput();
  }
  this->Surface->GetPointData()->SetNormals(nullptr);
  this->Surface->GetCellData()->SetNormals(nullptr);
  this->Distance = vtkSmartPointer<vtkImplicitPolyDataDistance>::New();
  this->Distance->SetInput(this->Surface);
}

LumenClearance::~LumenClearance() = default;

double LumenClearance::SignedDistance(const Eigen::Vector3d& point) const
{
  double x[3] = { point.x(), point.y(), point.z() };
  return this->Distance->EvaluateFunction(x);
}

} // namespace path
} // namespace lumen
