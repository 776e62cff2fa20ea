// The airway and colon phantoms through the stages: the surface of the truth mask, a path
// between two points of seeds.json, and the route of truth centreline it should follow.
#ifndef lumenOrganPhantomTesting_h
#define lumenOrganPhantomTesting_h

#include "lumenClearance.h"
#include "lumenPath.h"
#include "lumenPhantom.h"
#include "lumenPhantomTubes.h"
#include "lumenSurface.h"
#include "lumenTestMeshes.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>

#include <Eigen/Core>

#include <array>
#include <iostream>
#include <string>
#include <vector>

namespace lumen
{
namespace test
{

struct OrganPhantom
{
  phantom::Phantom Phantom;
  vtkSmartPointer<vtkPolyData> Surface;
};

inline OrganPhantom MakeOrganPhantom(const std::string& organ, bool collapsed = false)
{
  OrganPhantom p;
  phantom::PhantomParameters parameters;
  parameters.Organ = organ;
  parameters.Collapsed = collapsed;
  p.Phantom = phantom::Generate(parameters);
  surface::SurfaceParameters surface;
  surface.DecimatedTriangles = 0;
  p.Surface = surface::ExtractSurface(p.Phantom.Mask, surface).Mesh;
  return p;
}

inline std::array<double, 3> SeedPoint(const Json& point)
{
  return point.at("point").get<std::array<double, 3>>();
}

/// The truth centreline from the root's start to the tip of `branch`: the polylines of the
/// branches on its route (cell data BranchId), joined into one.
inline vtkSmartPointer<vtkPolyData> RouteCenterline(
  vtkPolyData* centerline, const std::vector<int>& route)
{
  vtkDataArray* ids = centerline->GetCellData()->GetArray("BranchId");
  vtkNew<vtkPoints> points;
  vtkNew<vtkPolyLine> line;
  for (int branch : route)
  {
    for (vtkIdType c = 0; c < centerline->GetNumberOfCells(); ++c)
    {
      if (static_cast<int>(ids->GetTuple1(c)) != branch)
      {
        continue;
      }
      vtkNew<vtkIdList> cell;
      centerline->GetCellPoints(c, cell);
      // A child's first point is its parent's last: skip it after the first branch.
      for (vtkIdType k = points->GetNumberOfPoints() > 0 ? 1 : 0; k < cell->GetNumberOfIds(); ++k)
      {
        line->GetPointIds()->InsertNextId(
          points->InsertNextPoint(centerline->GetPoint(cell->GetId(k))));
      }
    }
  }
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(line);
  auto result = vtkSmartPointer<vtkPolyData>::New();
  result->SetPoints(points);
  result->SetLines(lines);
  return result;
}

/// A point of the phantom's volume (LPS mm) in the coordinates of its analytic tree.
inline Eigen::Vector3d TreePoint(const double x[3])
{
  return Eigen::Vector3d(x[0], x[1], x[2]) -
    Eigen::Vector3d(
      phantom::FieldOfViewCentre[0], phantom::FieldOfViewCentre[1], phantom::FieldOfViewCentre[2]);
}

/// The points of `line` outside the organ's exact analytic lumen (the union of round cones).
inline int OutsideAnalyticLumen(vtkPolyData* line, const phantom::TubeTree& tree)
{
  int outside = 0;
  for (vtkIdType i = 0; i < line->GetNumberOfPoints(); ++i)
  {
    double x[3];
    line->GetPoint(i, x);
    outside += tree.IsInside(TreePoint(x)) ? 0 : 1;
  }
  return outside;
}

/// The path from `start` to `end` with the organ's path parameters, evaluated against
/// `reference` with the surface, and printed.
inline path::PathEvaluation MeasureRoute(const OrganPhantom& p, const std::string& organ,
  const std::array<double, 3>& start, const std::array<double, 3>& end, vtkPolyData* reference,
  const std::string& label)
{
  path::PathParameters parameters;
  parameters.ApplyOrgan(organ);
  parameters.Start = start;
  parameters.End = end;
  const path::PathResult result = path::ComputePath(p.Surface, parameters);
  const path::PathEvaluation e = path::EvaluatePath(result.Path, reference, p.Surface);
  std::cout << organ << " " << label << ": " << e.ToJson().dump() << ", max at ("
            << e.MaxDistancePoint[0] << ", " << e.MaxDistancePoint[1] << ", "
            << e.MaxDistancePoint[2] << "), " << e.MaxDistanceArcLength << " mm along" << std::endl;
  return e;
}

} // namespace test
} // namespace lumen

#endif
