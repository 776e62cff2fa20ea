// The numerical core of the lapped texture mapping (Praun, Finkelstein and Hoppe, "Lapped
// Textures", SIGGRAPH 2000; the 2013 report's §4.2 flattening and §4.3 Algorithm 2): patches are
// grown breadth-first over the dual graph from breadth-first seeds until every triangle is
// covered, each patch unfolded into the plane of its seed triangle and placed in the texture
// square at a scale in texels per mm with a random rotation. vtkLumenLappedTexture wraps it.
#ifndef lumenLappedTexture_h
#define lumenLappedTexture_h

#include "lumenDualGraph.h"
#include "lumenProgress.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace lumen
{
namespace texture
{

/// The rotation by `angle` (radians, right-handed) about the unit vector `axis`: the report's
/// §4.2 matrix (Rodrigues' formula; the report prints some signs of the sin terms wrongly, this
/// is the proper rotation, det = +1).
Eigen::Matrix3d RotationAboutAxis(const Eigen::Vector3d& axis, double angle);

/// The report's Figure 4.2: triangle (a, b, f) shares edge a-b with the already flattened
/// triangle (a, b, c). Rotates the free vertex f about the shared edge by the angle between the
/// two triangles' normals, into the plane of (a, b, c) on the far side of the edge. A rotation
/// about the edge keeps |f - a| and |f - b|, so a developable strip unfolds exactly.
Eigen::Vector3d UnfoldAcrossEdge(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
  const Eigen::Vector3d& c, const Eigen::Vector3d& f);

/// The valid ranges of the mapping's parameters, shared by LappedTextureParameters::Validate,
/// vtkLumenLappedTexture's setters and the stages that read the parameters from JSON.
constexpr double MinimumPatchSize = 1e-3; // mm
constexpr double MaximumPatchSize = 1e5;  // mm
constexpr double MinimumTexelsPerMm = 1e-3;
constexpr double MaximumTexelsPerMm = 1e4;
constexpr double MinimumMaxStretch = 1.0;
constexpr double MaximumMaxStretch = 100.0;
constexpr int MinimumTextureSize = 1;     // texels, width and height
constexpr int MaximumTextureSize = 65536; // texels, width and height

struct LappedTextureParameters
{
  double PatchSize = 16.0;   // mm, diameter of a patch on the surface, [1e-3, 1e5]
  double TexelsPerMm = 24.0; // texture resolution on the surface, [1e-3, 1e4]
  int TextureWidth = 512;    // texels, [1, 65536]
  int TextureHeight = 512;   // texels, [1, 65536]
  double MaxStretch = 1.5;   // singular values of the 3D->plane map stay in [1/s, s], s in [1, 100]
  bool CheckOverlap = true;  // stop growth where the unfolded patch would overlap itself
  bool RandomRotation = true; // rotate each patch by a random angle in the texture
  std::uint32_t Seed = 1;     // random rotations (same seed, same result)
  // How the overlap is checked: each patch grown without the test and its boundary checked
  // once it is finished (one simple closed curve: no overlap), grown again with the test at
  // every step only where the check fails (true); or the test at every step (false, slower).
  // The same patches either way.
  bool DeferOverlapTest = true;

  /// Throws lumen::ParameterError for a value outside its range (or not a number), naming the
  /// parameter by its JSON key (what() starts "patch_size: ...").
  void Validate() const;
};

/// Distortion summary over a set of triangles: area distortion |s1 s2 - 1| and angle distortion
/// s1 / s2 - 1, where s1 >= s2 are the singular values of the triangle's map from the surface
/// (mm) to the patch plane (mm). Both are 0 for an isometry.
struct DistortionStats
{
  double AreaMean = 0.0;
  double AreaP95 = 0.0;
  double AngleMean = 0.0;
  double AngleP95 = 0.0;
};

struct PatchInfo
{
  vtkIdType Seed = -1;
  vtkIdType NumberOfTriangles = 0;
  double Area = 0.0;     // mm^2 on the surface
  double Rotation = 0.0; // radians: texture = 0.5 + scale * rotate(Rotation) * plane
  DistortionStats Distortion;
};

struct LappedTextureResult
{
  // Ids are 32-bit, as the dual graph's (mesh::MaxDualGraphIndex): half the memory of 64-bit ones.
  std::vector<std::int32_t> PatchOfTriangle;      // per triangle, -1 when not covered
  std::vector<std::int32_t> CornerPoint;          // 3 per triangle: its output point
  std::vector<std::int32_t> PointSource;          // per output point: the input vertex it copies
  std::vector<std::array<float, 2>> PointTCoords; // per output point
  std::vector<std::array<double, 2>> PointPlane;  // per output point: mm in its patch's plane
  std::vector<float> AreaDistortion;              // per triangle (NaN for a degenerate one)
  std::vector<float> AngleDistortion;             // per triangle (NaN for a degenerate one)
  std::vector<PatchInfo> Patches;

  // Metrics, measured on the result (not assumed).
  vtkIdType CoveredTriangles = 0;    // with a patch and three finite texture coordinates
  vtkIdType FlippedTriangles = 0;    // texture mirrored against the patch's orientation
  vtkIdType DegenerateTriangles = 0; // zero area or a repeated vertex: a patch of their own
  DistortionStats Distortion;        // over all non-degenerate triangles
  double Coverage() const;           // CoveredTriangles / triangles, 1 for an empty mesh
};

/// Maps the mesh (points: 3 doubles per vertex) with lapped patches. Triangles across boundary
/// and non-manifold edges are not grown into; they are reached by later seeds. Reports progress
/// through `progress`, from the calling thread only, at least every 20 ms while the patches grow
/// (the two halves too), and throws lumen::CancelledError soon (within a patch or a pass over the
/// mesh) after it is cancelled. Throws
/// lumen::ParameterError for parameters out of range (LappedTextureParameters::Validate). A mesh of
/// 65,536 triangles or more is split at the median of its points along the longest axis of their
/// box (each triangle going with its centroid) and the two halves are grown at once (two
/// vtkSMPTools tasks), no patch crossing the split, each half drawing its patches' rotations from a
/// generator of its own; the result does not depend on the number of threads or their timing.
LappedTextureResult ComputeLappedTexture(const double* points, const mesh::TriangleMesh& mesh,
  const mesh::DualGraph& graph, const LappedTextureParameters& parameters,
  const Progress& progress = Progress());

/// ComputeLappedTexture with its buffers (result and working memory) kept between calls: no
/// allocation when the next mesh is no larger. Same results as the free function.
class LappedTextureMapper
{
public:
  LappedTextureMapper();
  ~LappedTextureMapper();
  LappedTextureMapper(const LappedTextureMapper&) = delete;
  LappedTextureMapper& operator=(const LappedTextureMapper&) = delete;

  const LappedTextureResult& Map(const double* points, const mesh::TriangleMesh& mesh,
    const mesh::DualGraph& graph, const LappedTextureParameters& parameters,
    const Progress& progress = Progress());
  const LappedTextureResult& GetResult() const { return this->Result; }
  LappedTextureResult&& TakeResult() { return std::move(this->Result); }
  /// Bytes held: the result (output) and the working buffers (capacities).
  std::size_t GetMemorySize() const;

private:
  void MeasureAgain(const double* points, const mesh::TriangleMesh& mesh);

  struct Workspace;
  std::unique_ptr<Workspace> Work;
  LappedTextureResult Result;
};

/// Praun-style overlapping patches ("splotches"): each patch grown on past its own triangles,
/// over its neighbours' triangles, up to `outerRadius` mm from its centre in its own plane (with
/// the same fold, stretch and overlap checks), so that drawn with an alpha mask that fades out
/// towards the texture square's rim it blends over its neighbours and the borders vanish.
/// Every overlay cell repeats one mesh triangle with the overlaying patch's coordinates.
struct SplotchLayers
{
  std::vector<vtkIdType> Triangle;    // per overlay cell: the mesh triangle it repeats
  std::vector<vtkIdType> Patch;       // per overlay cell: the patch whose texture it carries
  std::vector<vtkIdType> CornerPoint; // 3 per overlay cell: a base output point (a vertex of
                                      // the patch's own triangles) or base points + i for
                                      // PointSource[i]
  std::vector<vtkIdType> PointSource; // per new point: the input vertex it copies
  std::vector<std::array<float, 2>> PointTCoords; // per new point
};

/// The splotch layers of a lapped mapping `base` (from ComputeLappedTexture with the same mesh,
/// graph and parameters). outerRadius > PatchSize / 2, else there is nothing to overlap and the
/// layers are empty. Throws lumen::ParameterError for parameters out of range.
SplotchLayers ComputeSplotchLayers(const double* points, const mesh::TriangleMesh& mesh,
  const mesh::DualGraph& graph, const LappedTextureResult& base,
  const LappedTextureParameters& parameters, double outerRadius,
  const Progress& progress = Progress());

/// The singular values (s1 >= s2) and determinant sign of the map taking the 3D triangle (p0,
/// p1, p2) to the 2D triangle (u0, u1, u2). Returns false for a degenerate 3D triangle.
bool TriangleStretch(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2, const Eigen::Vector2d& u0, const Eigen::Vector2d& u1,
  const Eigen::Vector2d& u2, double& s1, double& s2, double& det);

} // namespace texture
} // namespace lumen

#endif
