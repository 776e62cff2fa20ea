#include "lumenCoverageStudy.h"

#include "lumenError.h"

#include <vtkPolyData.h>
#include <vtkSelectEnclosedPoints.h>

#include <algorithm>
#include <sstream>

namespace lumen
{
namespace rendering
{

namespace
{
Json FiguresJson(const CoverageFigures& figures)
{
  return Json{ { "area_fraction", figures.AreaFraction() },
    { "triangle_fraction", figures.TriangleFraction() }, { "seen_area_mm2", figures.SeenArea },
    { "seen_triangles", figures.SeenTriangles } };
}
} // namespace

Json CoverageStudy::ToJson() const
{
  Json after = FiguresJson(this->AfterVisits);
  after["patches_visited"] = this->Visits.PatchesVisited;
  after["patches_unreachable"] = this->Visits.PatchesUnreachable;
  after["largest_unseen_patch_mm2"] = this->LargestUnseenPatch;
  return Json{ { "path_samples", this->PathSamples }, { "triangles", this->OneWay.Triangles },
    { "area_mm2", this->OneWay.TotalArea }, { "one_way", FiguresJson(this->OneWay) },
    { "back", FiguresJson(this->Back) }, { "both_ways", FiguresJson(this->BothWays) },
    { "after_visits", after } };
}

void CheckPathInside(vtkPolyData* surface, vtkPolyData* path)
{
  if (!path || path->GetNumberOfPoints() == 0)
  {
    throw Error("the path has no points");
  }
  vtkNew<vtkSelectEnclosedPoints> enclosed;
  // The default tolerance is a fraction of the bounds (0.4 mm on a colon): too coarse near a fold.
  enclosed->SetTolerance(1e-6);
  enclosed->Initialize(surface);
  for (vtkIdType i = 0; i < path->GetNumberOfPoints(); ++i)
  {
    double x[3];
    path->GetPoint(i, x);
    if (!enclosed->IsInsideSurface(x))
    {
      std::ostringstream s;
      s << "path sample " << i << " at (" << x[0] << ", " << x[1] << ", " << x[2]
        << ") is not inside the surface";
      enclosed->Complete();
      throw Error(s.str());
    }
  }
  enclosed->Complete();
}

CoverageStudy RunCoverageStudy(vtkPolyData* surface, vtkPolyData* path,
  const CoverageParameters& coverageParameters, const VisitParameters& visitParameters,
  const Progress& progress)
{
  visitParameters.Validate();
  Coverage coverage(surface, coverageParameters);
  CoverageStudy study;
  const std::vector<ViewPose> forward = PathPoses(path, PathDirection::Forward);
  const std::vector<ViewPose> back = PathPoses(path, PathDirection::Backward);
  study.PathSamples = static_cast<vtkIdType>(forward.size());
  coverage.Update(forward, progress.Sub(0.0, 0.3, "one way"));
  study.OneWay = coverage.GetFigures();
  const std::vector<unsigned char> oneWay = coverage.GetSeen();
  coverage.Reset();
  coverage.Update(back, progress.Sub(0.3, 0.6, "back"));
  study.Back = coverage.GetFigures();
  // Seen both ways is the union: each pose's view does not depend on the others.
  std::vector<unsigned char> both = coverage.GetSeen();
  for (size_t c = 0; c < both.size(); ++c)
  {
    both[c] = both[c] || oneWay[c];
  }
  coverage.SetSeen(both);
  study.BothWays = coverage.GetFigures();
  study.Visits =
    VisitUnseenPatches(coverage, path, visitParameters, progress.Sub(0.6, 1.0, "unseen patches"));
  study.AfterVisits = coverage.GetFigures();
  const std::vector<UnseenPatch> left = FindUnseenPatches(coverage, 0.0);
  study.LargestUnseenPatch = left.empty() ? 0.0 : left.front().Area;
  study.SeenSurface = coverage.GetSeenSurface();
  return study;
}

} // namespace rendering
} // namespace lumen
