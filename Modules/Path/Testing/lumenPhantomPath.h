// The path on the synthetic phantom: the surface of its truth mask, the path between the
// esophagus and duodenum ends of seeds.json, and its evaluation against truth-centerline.
#ifndef lumenPhantomPath_h
#define lumenPhantomPath_h

#include "lumenPath.h"
#include "lumenPhantom.h"
#include "lumenPhantomAnatomy.h"
#include "lumenSurface.h"

#include <vtkPolyData.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <limits>
#include <string>

namespace lumen
{
namespace test
{

struct PhantomSurface
{
  lumen::phantom::Phantom Phantom;
  vtkSmartPointer<vtkPolyData> Surface;
  std::array<double, 3> Start{};
  std::array<double, 3> End{};
};

inline PhantomSurface MakePhantomSurface(const std::string& size)
{
  PhantomSurface p;
  lumen::phantom::PhantomParameters parameters;
  parameters.Size = size;
  p.Phantom = lumen::phantom::Generate(parameters);
  lumen::surface::SurfaceParameters surface;
  surface.DecimatedTriangles = 0;
  p.Surface = lumen::surface::ExtractSurface(p.Phantom.Mask, surface).Mesh;
  for (int k = 0; k < 3; ++k)
  {
    p.Start[k] = p.Phantom.Seeds["start"]["point"][k].get<double>();
    p.End[k] = p.Phantom.Seeds["end"]["point"][k].get<double>();
  }
  return p;
}

/// A path's evaluation against the truth centreline (inside the lumen as LumenClearance, the
/// check the spline refinement enforces, sees it on the surface), with the phantom's exact
/// analytic lumen as a second judge of "inside".
struct PhantomPathEvaluation : lumen::path::PathEvaluation
{
  double AnalyticInsideFraction = 0.0;   ///< points strictly inside Anatomy's lumen
  double AnalyticMinimumClearance = 0.0; ///< smallest distance to the analytic wall (mm)
};

/// The fraction of `path`'s points inside the phantom's analytic lumen (Anatomy::Evaluate, in the
/// frame centred on the field of view), and the smallest distance from one to the wall.
inline void MeasureAnalyticInside(vtkPolyData* path, double& insideFraction, double& clearance)
{
  const auto& anatomy = lumen::phantom::Anatomy::Get();
  const auto& c = lumen::phantom::FieldOfViewCentre;
  const Eigen::Vector3d centre(c[0], c[1], c[2]);
  const vtkIdType n = path->GetNumberOfPoints();
  vtkIdType inside = 0;
  clearance = std::numeric_limits<double>::max();
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    path->GetPoint(i, x);
    const double d = anatomy.Evaluate(Eigen::Vector3d(x[0], x[1], x[2]) - centre).Distance;
    inside += d < 0.0 ? 1 : 0;
    clearance = std::min(clearance, -d);
  }
  insideFraction = n > 0 ? static_cast<double>(inside) / n : 0.0;
}

/// The path between seeds.json's start and end at `spacing` (written even where it leaves the
/// lumen, so that the evaluation shows how), evaluated against the truth centreline and printed.
/// With `centroids` the slice centroids are evaluated instead of the spline (no refinement).
inline PhantomPathEvaluation MeasurePhantomPath(
  const PhantomSurface& p, const std::string& planes, double spacing, bool centroids = false)
{
  lumen::path::PathParameters parameters;
  parameters.Start = p.Start;
  parameters.End = p.End;
  parameters.Planes = planes;
  parameters.PlaneSpacing = spacing;
  parameters.AllowOutside = true;
  if (centroids)
  {
    parameters.MaximumRefinements = 0;
  }
  const auto result = lumen::path::ComputePath(p.Surface, parameters);
  vtkPolyData* path = centroids ? result.Centroids : result.Path;
  PhantomPathEvaluation e;
  static_cast<lumen::path::PathEvaluation&>(e) =
    lumen::path::EvaluatePath(path, p.Phantom.Centerline, p.Surface);
  MeasureAnalyticInside(path, e.AnalyticInsideFraction, e.AnalyticMinimumClearance);
  std::cout << p.Phantom.Parameters.Size << " " << planes << " " << spacing << " mm"
            << (centroids ? " (centroids)" : "") << ", " << result.PlanesCut
            << " planes cut: " << e.ToJson().dump() << ", analytic lumen: inside "
            << e.AnalyticInsideFraction << ", clearance " << e.AnalyticMinimumClearance << " mm"
            << std::endl;
  return e;
}

} // namespace test
} // namespace lumen

#endif
