// WallCollision::IsInside: which side of the wall a point is on.
#include "lumenCollision.h"

#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

namespace lumen
{
namespace rendering
{

namespace
{
/// +1 when the closed surface's triangles wind with outward normals (positive enclosed volume by
/// the divergence theorem), -1 when inward.
int SurfaceWinding(vtkPolyData* surface)
{
  double volume = 0.0;
  vtkCellArray* polys = surface->GetPolys();
  vtkPoints* points = surface->GetPoints();
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    if (n != 3)
    {
      continue;
    }
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k)
    {
      points->GetPoint(ids[k], p[k].data());
    }
    volume += p[0].dot(p[1].cross(p[2]));
  }
  return volume >= 0.0 ? 1 : -1;
}
} // namespace

bool WallCollision::IsInside(const Eigen::Vector3d& x, double clearance) const
{
  if (this->Winding == 0)
  {
    this->Winding = SurfaceWinding(this->Surface);
  }
  const WallPoint wall = this->Locator.FindClosestPoint(x); // exact: its triangle gives the side
  return wall.Distance >= clearance && this->Winding * (wall.Point - x).dot(wall.Normal) > 0.0;
}

} // namespace rendering
} // namespace lumen
