// The path on the synthetic phantom: the surface of its truth mask, the path between the
// esophagus and duodenum ends of seeds.json, and its evaluation against truth-centerline.
#ifndef lumenPhantomPath_h
#define lumenPhantomPath_h

#include "lumenPath.h"
#include "lumenPhantom.h"
#include "lumenSurface.h"

#include <vtkPolyData.h>

#include <array>
#include <iostream>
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

/// The path between seeds.json's start and end at `spacing` (written even where it leaves the
/// lumen, so that the evaluation shows how), evaluated against the truth centreline and printed.
/// With `centroids` the slice centroids are evaluated instead of the spline (no refinement).
inline lumen::path::PathEvaluation MeasurePhantomPath(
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
  const auto e = lumen::path::EvaluatePath(
    centroids ? result.Centroids : result.Path, p.Phantom.Centerline, p.Surface);
  std::cout << p.Phantom.Parameters.Size << " " << planes << " " << spacing << " mm"
            << (centroids ? " (centroids)" : "") << ", " << result.PlanesCut
            << " planes cut: " << e.ToJson().dump() << std::endl;
  return e;
}

} // namespace test
} // namespace lumen

#endif
