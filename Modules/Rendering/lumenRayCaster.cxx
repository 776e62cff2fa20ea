#include "lumenRayCaster.h"

#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkMath.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkStaticCellLocator.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace lumen
{
namespace rendering
{

struct RayCaster::Internals
{
  vtkSmartPointer<vtkPolyData> Surface;
  struct Local
  {
    vtkSmartPointer<vtkStaticCellLocator> Locator;
    vtkSmartPointer<vtkGenericCell> Cell;
  };
  // Mutable: a thread's locator is built lazily inside the const Cast.
  mutable vtkSMPThreadLocal<Local> Locals;
  mutable std::mutex BuildMutex;
  vtkNew<vtkPolyData> Centroids;
  vtkNew<vtkStaticPointLocator> CentroidLocator;
  double LargestReach = 0.0; // largest distance from a cell's centroid to one of its points
};

RayCaster::RayCaster(vtkPolyData* surface)
  : I(new Internals)
{
  this->I->Surface = vtkSmartPointer<vtkPolyData>::New();
  this->I->Surface->ShallowCopy(surface);
  // Built once here so that GetCell from the threads only reads.
  this->I->Surface->BuildCells();
  vtkPolyData* mesh = this->I->Surface;
  vtkNew<vtkPoints> centroids;
  centroids->SetDataTypeToDouble();
  centroids->SetNumberOfPoints(mesh->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    mesh->GetCellPoints(c, ids);
    double centre[3] = { 0.0, 0.0, 0.0 };
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double p[3];
      mesh->GetPoint(ids->GetId(k), p);
      vtkMath::Add(centre, p, centre);
    }
    if (ids->GetNumberOfIds() > 0)
    {
      vtkMath::MultiplyScalar(centre, 1.0 / ids->GetNumberOfIds());
    }
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double p[3];
      mesh->GetPoint(ids->GetId(k), p);
      this->I->LargestReach =
        std::max(this->I->LargestReach, std::sqrt(vtkMath::Distance2BetweenPoints(p, centre)));
    }
    centroids->SetPoint(c, centre);
  }
  this->I->Centroids->SetPoints(centroids);
  this->I->CentroidLocator->SetDataSet(this->I->Centroids);
  this->I->CentroidLocator->BuildLocator();
}

void RayCaster::CellsNear(
  const std::array<double, 3>& centre, double radius, vtkIdList* cells) const
{
  this->I->CentroidLocator->FindPointsWithinRadius(
    radius + this->I->LargestReach, centre.data(), cells);
}

RayCaster::~RayCaster() = default;

vtkIdType RayCaster::Cast(const std::array<double, 3>& from, const std::array<double, 3>& to,
  std::array<double, 3>* hit, double* t) const
{
  Internals::Local& local = this->I->Locals.Local();
  if (!local.Locator)
  {
    // One build at a time: each build is itself parallel and two at once only compete.
    std::lock_guard<std::mutex> lock(this->I->BuildMutex);
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(this->I->Surface);
    // Small bins: a ray's cost is the bins it walks through until it meets a wall, and the
    // default (10 cells a bin, at most 5,000 bins) makes them large on a whole colon. About two
    // cells a bin measured twice as fast on the medium phantom.
    locator->SetNumberOfCellsPerNode(2);
    locator->SetMaxNumberOfBuckets(std::max<vtkIdType>(5000, this->I->Surface->GetNumberOfCells()));
    locator->BuildLocator();
    local.Locator = locator;
    local.Cell = vtkSmartPointer<vtkGenericCell>::New();
  }
  double parameter = 0.0;
  double x[3];
  double pcoords[3];
  int subId = 0;
  vtkIdType cell = -1;
  if (!local.Locator->IntersectWithLine(
        from.data(), to.data(), 0.0, parameter, x, pcoords, subId, cell, local.Cell))
  {
    return -1;
  }
  if (hit)
  {
    *hit = { x[0], x[1], x[2] };
  }
  if (t)
  {
    *t = parameter;
  }
  return cell;
}

void RayCaster::CellsNearPlane(const std::array<double, 3>& centre,
  const std::array<double, 3>& normal, double radius, vtkIdList* cells) const
{
  this->CellsNear(centre, radius, cells);
  const double* c = static_cast<const double*>(this->I->Centroids->GetPoints()->GetVoidPointer(0));
  const double reach = this->I->LargestReach;
  vtkIdType kept = 0;
  for (vtkIdType i = 0; i < cells->GetNumberOfIds(); ++i)
  {
    const vtkIdType cell = cells->GetId(i);
    const double* p = c + 3 * cell;
    const double side = (p[0] - centre[0]) * normal[0] + (p[1] - centre[1]) * normal[1] +
      (p[2] - centre[2]) * normal[2];
    if (std::abs(side) <= reach)
    {
      cells->SetId(kept++, cell);
    }
  }
  cells->SetNumberOfIds(kept);
}

} // namespace rendering
} // namespace lumen
