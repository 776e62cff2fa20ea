// The path stage as one call, shared by `lumen path`, `lumen run` and the viewer: slice
// centroids (vtkLumenSliceCentroids) -> B-spline path with the clearance check
// (vtkLumenBSplinePath), and the comparison of a path with a reference centreline.
#ifndef lumenPath_h
#define lumenPath_h

#include "lumenJson.h"
#include "lumenPathRanges.h"
#include "lumenProgress.h"

#include <vtkSmartPointer.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace path
{
class LumenClearance;

/// Everything a user sets for the path; read from and written to JSON (the `path` section of
/// run.json, keys in snake case of the member names: plane_spacing, control_points, ...).
struct PathParameters
{
  std::string Planes = "adaptive";    ///< adaptive, route (a tube too) or axis
  double PlaneSpacing = 5.0;          ///< mm between planes, [0.01, 1000]; the march is fragile
                                      ///< at spacings near the mesh's triangle size
  int Degree = 3;                     ///< B-spline degree, 1..7
  int NumberOfControlPoints = 0;      ///< 0: one per three centroids
  double Step = 1.0;                  ///< output arc-length step, mm, (0, 1000]
  double MinimumClearanceRatio = 0.3; ///< clearance / local radius every sample needs, [0, 1]
  int MaximumRefinements = 20;        ///< refinement rounds, 0..1000
  bool AllowOutside = false;          ///< write a path that leaves the lumen (with a warning)
  std::optional<std::array<double, 3>> Start; ///< mm; default: found automatically
  std::optional<std::array<double, 3>> End;   ///< mm; default: where the lumen ends
  /// mm, a point outside the lumen (a nodule): the path goes to the branch whose wall comes
  /// nearest it and ends in that branch's middle there.
  std::optional<std::array<double, 3>> Target;
  /// mm, a point inside the lumen (`lumen run` sets the segmentation's first seed): with no
  /// start on a branching lumen the path starts at the open end nearest it along the lumen.
  std::optional<std::array<double, 3>> Seed;
  bool AllBranches = false; ///< on a branching lumen: one path per branch tip (BranchId)
  bool Strict = false;      ///< a path that stays inside but misses the clearance is an error

  /// Sets the plane spacing and the clearance for a lumen of that organ (one of
  /// segmentation::SegmentationParameters::OrganNames()): finer planes in narrow or winding
  /// lumens, less clearance in irregular ones. Throws lumen::ParameterError naming `name`.
  void ApplyOrgan(const std::string& organ, const std::string& name = "organ");
  /// Throws lumen::ParameterError naming the parameter by its JSON key.
  void Validate() const;
  Json ToJson() const;
  static PathParameters FromJson(const Json& json, const std::string& context);
};

struct PathResult
{
  vtkSmartPointer<vtkPolyData> Centroids;
  vtkSmartPointer<vtkPolyData> Path;
  std::string Report;                ///< what the spline filter did (refinements, clearance)
  std::vector<std::string> Warnings; ///< also sent to lumen::log::Warning
  int PlanesCut = 0;
  /// "march" (one tube: the adaptive march from end to end) or "route" (a branching lumen, a
  /// target or all branches: the planes along the route through the distance map).
  std::string Method = "march";
  int BranchTips = 0; ///< route: branch tips found (the start's end excluded)
  int Paths = 1;      ///< polylines in Path (all branches: one per tip that gave a path)
  /// With a target: the distance (mm) from the target to the chosen branch's wall, and from the
  /// path's last point to the target.
  double TargetWallDistance = -1.0;
  double TargetEndDistance = -1.0;
};

/// Centroids and path on a lumen surface (mm). On a branching lumen (two or more branch tips
/// besides the start's end), with a target or with AllBranches, the planes are placed along the
/// route (lumenRoute.h, lumenBranchPath.h); with no start given the route starts at the open
/// end nearest the seed, or without one at the tip of the widest branch, and with no end goes
/// to the farthest tip. Otherwise the adaptive march
/// (lumenCentroids.h). Throws lumen::Error with the filters' message
/// when a step fails (a start outside the lumen, too few centroids, a path that leaves it).
PathResult ComputePath(
  vtkPolyData* surface, const PathParameters& parameters, const Progress& progress = {});

/// The part of `surface` a path runs in. A surface of one point-connected component is
/// returned as it is (and `note` is empty). Of several, the component whose wall comes nearest
/// the start point (or the end point, or, with neither, the seed), and with none of them the
/// largest; `note` says which ("the mesh has 2 components; the path runs in ..."). Throws
/// lumen::Error when the start and the end lie in different components.
vtkSmartPointer<vtkPolyData> PathComponent(
  vtkPolyData* surface, const PathParameters& parameters, std::string& note);

struct PathEvaluation
{
  double MeanDistance = 0.0; ///< path samples to the reference, over the common span (mm)
  double P95Distance = 0.0;
  double MaxDistance = 0.0;
  std::array<double, 3> MaxDistancePoint{ 0.0, 0.0, 0.0 }; ///< the path sample farthest away
  double MaxDistanceArcLength = 0.0; ///< that sample's arc length along the path (mm)
  double Coverage = 0.0; ///< fraction of the reference's length within Tolerance of the path
  double Tolerance = 0.0;
  int ReferenceLine = 0; ///< the reference polyline compared (the nearest branch)
  int Samples = 0;
  int SamplesInCommonSpan = 0;
  double PathLength = 0.0;
  double ReferenceLength = 0.0;
  bool HasMesh = false;
  double InsideFraction = 0.0;   ///< with a mesh: samples inside the lumen
  double MinimumClearance = 0.0; ///< with a mesh: smallest distance to the wall (mm, < 0 outside)
  Json ToJson() const;
};

/// Compares a path with a reference centreline (one or more polylines; the nearest is used).
/// Throws lumen::Error for an empty path or reference.
PathEvaluation EvaluatePath(
  vtkPolyData* path, vtkPolyData* reference, vtkPolyData* mesh = nullptr, double tolerance = 4.0);
/// The same with the mesh's clearance built once by the caller (many paths on one mesh).
PathEvaluation EvaluatePath(vtkPolyData* path, vtkPolyData* reference,
  const LumenClearance& clearance, double tolerance = 4.0);

} // namespace path
} // namespace lumen

#endif
