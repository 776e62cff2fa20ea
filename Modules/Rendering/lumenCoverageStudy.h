// The coverage study of a walk-through as `lumen coverage` reports it and the viewer shows it:
// the surface seen flying the path one way, back, both ways, and after visiting the unseen
// patches in order (lumenCoverage.h), by area and by triangles.
#ifndef lumenCoverageStudy_h
#define lumenCoverageStudy_h

#include "lumenCoverage.h"
#include "lumenJson.h"
#include "lumenProgress.h"

#include <vtkSmartPointer.h>

class vtkPolyData;

namespace lumen
{
namespace rendering
{

struct CoverageStudy
{
  CoverageFigures OneWay;
  CoverageFigures Back;
  CoverageFigures BothWays;
  CoverageFigures AfterVisits;
  VisitResult Visits;
  vtkIdType PathSamples = 0;
  double LargestUnseenPatch = 0.0; // mm², after the visits (patches of any size)
  /// The surface with the cell array "Seen" (0/1) after the visits.
  vtkSmartPointer<vtkPolyData> SeenSurface;

  /// {"path_samples", "triangles", "area_mm2", "one_way", "back", "both_ways", "after_visits"};
  /// each figure is {"area_fraction", "triangle_fraction", "seen_area_mm2", "seen_triangles"},
  /// after_visits adds "patches_visited", "patches_unreachable" and
  /// "largest_unseen_patch_mm2".
  Json ToJson() const;
};

/// Throws lumen::Error naming the first sample of `path` that is not inside the closed
/// `surface` (vtkSelectEnclosedPoints), or when the path has no points.
void CheckPathInside(vtkPolyData* surface, vtkPolyData* path);

/// Runs the study with the ray-cast method (no display needed). Throws lumen::ParameterError for
/// bad parameters and lumen::Error for a surface without triangles or a path without tangents.
CoverageStudy RunCoverageStudy(vtkPolyData* surface, vtkPolyData* path,
  const CoverageParameters& coverage = {}, const VisitParameters& visits = {},
  const Progress& progress = {});

} // namespace rendering
} // namespace lumen

#endif
