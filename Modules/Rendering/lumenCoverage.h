// Surface coverage of a virtual endoscopy: which triangles of the lumen surface a camera has seen
// over a fly-through or the walk-through, how much of the wall (by area and by triangles) that is,
// and where the largest unseen patches are, so that they can be visited in turn (the missed-patch
// review of CT colonography, whose studies report the coverage one way, both ways and after the
// review).
//
// A triangle counts as seen from a pose when its centroid is within the viewing distance, inside
// the circular field of view (the cone of half the field-of-view angle around the view
// direction), the triangle faces the camera (its outward normal points away from it: the camera
// looks at the inside of the wall) and no nearer wall hides it. Two ways decide the last part:
//  - RayCast: a line of sight from the camera to each candidate centroid, tested against the
//    wall's bounding-volume hierarchy (lumenWallLocator.h); the triangle is seen when no wall
//    crosses it before the centroid (the same decision as "the first wall a
//    vtkStaticCellLocator ray meets is that triangle", which the tests check, at a fraction of
//    the cost: the search stops at the first wall found). Exact per triangle, needs no display;
//    used by `lumen coverage` and as the reference in the tests. Update casts no ray to a
//    triangle already seen; a single pose's whole visible set costs a ray each.
//  - DepthBuffer: the surface rendered offscreen (unlit) and its depth buffer read back, as a
//    shadow map: a candidate is seen when its centroid is no deeper than the wall drawn around
//    its pixel. The per-frame method for the viewer (one render of the wall within the viewing
//    distance and one read-back, no ray per triangle), needs an OpenGL window; it can differ from
//    the ray cast at silhouettes (a pixel's worth of wall behind a fold's edge). Colouring
//    triangles by id instead would miss every triangle smaller than a pixel, which at grazing
//    angles is most of the far wall.
#ifndef lumenCoverage_h
#define lumenCoverage_h

#include "lumenProgress.h"
#include "lumenWalkThrough.h"

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

class vtkPolyData;
class vtkRenderWindow;

namespace lumen
{
namespace rendering
{

/// Where a camera is and where it looks (mm, world coordinates), as vtkCamera has it. The
/// walk-through's CameraPose (position and orientation) converts to and from it.
struct ViewPose
{
  std::array<double, 3> Position{ 0.0, 0.0, 0.0 };
  std::array<double, 3> FocalPoint{ 1.0, 0.0, 0.0 };
  std::array<double, 3> ViewUp{ 0.0, 0.0, 1.0 };
};

/// The walk-through's pose as a view pose looking `focalDistance` mm ahead.
inline ViewPose ToViewPose(const CameraPose& pose, double focalDistance = 10.0)
{
  const Eigen::Vector3d focal = pose.Position + focalDistance * pose.Direction();
  const Eigen::Vector3d up = pose.Up();
  return { { pose.Position.x(), pose.Position.y(), pose.Position.z() },
    { focal.x(), focal.y(), focal.z() }, { up.x(), up.y(), up.z() } };
}

struct CoverageParameters
{
  ///@{
  /// Full angle of the circular field of view in degrees, [30, 170]; default 110 (an endoscope's
  /// wide-angle lens).
  double FieldOfView = 110.0;
  /// Distance beyond which the wall counts as not seen (mm), > 0; default 60.
  double ViewingDistance = 60.0;
  /// Side of the square image the depth-buffer method renders (pixels), [64, 4096].
  int ImageSize = 512;
  ///@}

  /// Throws lumen::ParameterError naming "fov", "distance" or "image_size".
  void Validate() const;
};

enum class VisibilityMethod
{
  RayCast,
  DepthBuffer
};

/// Seen area and triangles, and their fractions of the whole surface.
struct CoverageFigures
{
  double SeenArea = 0.0; // mm²
  double TotalArea = 0.0;
  vtkIdType SeenTriangles = 0;
  vtkIdType Triangles = 0;
  double AreaFraction() const { return this->TotalArea > 0 ? this->SeenArea / this->TotalArea : 0; }
  double TriangleFraction() const
  {
    return this->Triangles > 0 ? double(this->SeenTriangles) / double(this->Triangles) : 0.0;
  }
};

/// Accumulates the triangles of one surface seen over camera poses. Cell ids are those of the
/// surface; cells that are not triangles are ignored (never seen, not counted).
class Coverage
{
public:
  /// Throws lumen::ParameterError for bad parameters and lumen::Error when the surface has no
  /// triangles. The surface must stay unchanged while this object lives.
  Coverage(vtkPolyData* surface, const CoverageParameters& parameters = {});
  ~Coverage();
  Coverage(const Coverage&) = delete;
  Coverage& operator=(const Coverage&) = delete;

  /// The method Update and Visible use; DepthBuffer needs SetRenderWindow first. Default RayCast.
  void SetMethod(VisibilityMethod method);
  VisibilityMethod GetMethod() const;

  /// The window the depth-buffer method renders into (offscreen, multisampling off, used for
  /// nothing else: its size is set to ImageSize² and a renderer is added). Kept by reference.
  void SetRenderWindow(vtkRenderWindow* window);

  /// The triangles visible from `pose` (sorted ids), without changing what has been seen.
  std::vector<vtkIdType> Visible(const ViewPose& pose);

  /// The triangles visible from `pose` that have not been seen yet (sorted ids): cheaper than
  /// Visible for the ray cast, which casts no ray to a triangle seen before.
  std::vector<vtkIdType> VisibleUnseen(const ViewPose& pose);

  /// Marks the triangles visible from `pose` as seen; returns how many were not seen before.
  vtkIdType Update(const ViewPose& pose);

  /// Update for every pose in turn; `progress` reports the fraction of poses done.
  void Update(const std::vector<ViewPose>& poses, const Progress& progress = {});

  /// Forgets everything seen.
  void Reset();

  /// 1 for every cell seen, 0 otherwise (one entry per cell of the surface).
  const std::vector<unsigned char>& GetSeen() const;
  /// Marks cells as seen or not (one entry per cell); throws lumen::Error on a size mismatch.
  void SetSeen(const std::vector<unsigned char>& seen);

  CoverageFigures GetFigures() const;

  /// A shallow copy of the surface with the cell-data array "Seen" (unsigned char, 0/1).
  vtkSmartPointer<vtkPolyData> GetSeenSurface() const;

  vtkPolyData* GetSurface() const;
  const CoverageParameters& GetParameters() const;
  /// Per cell: area (0 for a cell that is not a triangle), centroid and outward unit normal.
  const std::vector<double>& GetAreas() const;
  const std::vector<std::array<double, 3>>& GetCentroids() const;
  const std::vector<std::array<double, 3>>& GetNormals() const;

  /// The triangles that share an edge with triangle `cell` (built at the first call).
  const std::vector<vtkIdType>& GetEdgeNeighbours(vtkIdType cell);

  /// The first triangle a ray from `from` to `to` meets and the point it meets it at (cell -1
  /// when the segment meets nothing). Thread-safe.
  vtkIdType CastRay(const std::array<double, 3>& from, const std::array<double, 3>& to,
    std::array<double, 3>* hit = nullptr) const;

private:
  struct Internals;
  std::unique_ptr<Internals> I;
};

/// Which way the walk-through is flown.
enum class PathDirection
{
  Forward,  ///< from the first sample to the last, looking along Tangent
  Backward, ///< from the last sample to the first, looking against Tangent
  Both      ///< Forward, then Backward
};

/// The camera poses of the walk-through: at each sample of the path (the polyline written by
/// `lumen path`), looking along its "Tangent" point array (reversed for Backward) with its
/// rotation-minimising frame normal ("Normal" or "Normals", else the point normals) as view-up.
/// Throws lumen::Error naming the array when Tangent is missing, or when the path has no points.
std::vector<ViewPose> PathPoses(vtkPolyData* path, PathDirection direction);

/// A connected set of unseen triangles (over shared edges).
struct UnseenPatch
{
  std::vector<vtkIdType> Cells;
  double Area = 0.0;                  // mm²
  std::array<double, 3> Centroid{};   // area-weighted centroid of its triangles
  std::array<double, 3> MeanNormal{}; // area-weighted mean outward normal (unit, or 0)
};

/// The unseen patches of at least `minimumArea` mm², largest first. Cells flagged in `exclude`
/// (one entry per cell, may be empty) are left out.
std::vector<UnseenPatch> FindUnseenPatches(
  Coverage& coverage, double minimumArea, const std::vector<unsigned char>& exclude = {});

/// A pose inside the lumen that shows as much of `patch` as it can: candidates are the patch's
/// triangle nearest its centroid seen from inward along that triangle's normal (half-way to the
/// opposite wall, at most the viewing distance) and from the path samples nearest to it with a
/// clear line of sight; the one that sees most of the patch's area wins. False when none sees
/// any of it.
bool PoseForPatch(Coverage& coverage, const UnseenPatch& patch, vtkPolyData* path, ViewPose& pose);

struct VisitParameters
{
  ///@{
  /// Patches smaller than this are not visited (mm²), >= 0; default 1.
  double MinimumPatchArea = 1.0;
  /// At most this many poses are added, [0, 100000]; default 500.
  int MaximumPoses = 500;
  ///@}

  /// Throws lumen::ParameterError naming "minimum_patch_area" or "maximum_poses".
  void Validate() const;
};

struct VisitResult
{
  std::vector<ViewPose> Poses; // in the order they were visited
  int PatchesVisited = 0;      // patches a pose was added for
  int PatchesUnreachable = 0;  // patches no candidate pose could show
};

/// Visits the unseen patches in order: the largest one above the minimum area gets a pose
/// (PoseForPatch) that is added to the coverage, then the patches are found again; until no
/// patch is left or the pose limit is reached. A patch no pose can show is skipped from then on.
VisitResult VisitUnseenPatches(Coverage& coverage, vtkPolyData* path,
  const VisitParameters& parameters = {}, const Progress& progress = {});

} // namespace rendering
} // namespace lumen

#endif
