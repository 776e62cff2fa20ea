#include "lumenRayCaster.h"

#include <vtkGenericCell.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkStaticCellLocator.h>

#include <algorithm>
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
};

RayCaster::RayCaster(vtkPolyData* surface)
  : I(new Internals)
{
  this->I->Surface = vtkSmartPointer<vtkPolyData>::New();
  this->I->Surface->ShallowCopy(surface);
  // Built once here so that GetCell from the threads only reads.
  this->I->Surface->BuildCells();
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

} // namespace rendering
} // namespace lumen
