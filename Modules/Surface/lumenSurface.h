// Surface extraction (issue: surface and walk-through path; report, section "surface"): the
// lumen's boundary from a segmentation mask or a level-set image, in the volume's physical
// (LPS, mm) frame so it overlays the image. Flying edges at the iso-value (sub-voxel: the mask's
// 0.5 crossing or the level set's zero), the component that contains the seed (else the
// largest), windowed-sinc smoothing, outward normals, and a decimated copy for the model view
// (the report used 28,547 triangles there, 667,900 for the full model). A quality report says
// whether the mesh is fit for the path: closed, manifold, one component, its genus.
#ifndef lumenSurface_h
#define lumenSurface_h

#include "lumenJson.h"
#include "lumenProgress.h"

#include <vtkSmartPointer.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

class vtkImageData;
class vtkPolyData;

namespace lumen
{
namespace surface
{

/// Everything a user sets for the surface; read from and written to JSON.
struct SurfaceParameters
{
  std::string Input = "mask";                ///< mask (lumen > 0) or levelset (lumen < 0)
  std::optional<double> IsoValue;            ///< default 0.5 for a mask, 0 for a level set
  int SmoothingIterations = 20;              ///< windowed-sinc iterations, 0..500 (0: none)
  double PassBand = 0.1;                     ///< windowed-sinc pass band, (0, 2]
  int DecimatedTriangles = 28547;            ///< triangles of the model-view copy (0: none)
  std::optional<std::array<double, 3>> Seed; ///< mm; keep the component nearest to it

  void Validate() const;
  Json ToJson() const;
  static SurfaceParameters FromJson(const Json& json, const std::string& context);
};

struct SurfaceQuality
{
  long long Points = 0;
  long long Triangles = 0;
  long long Edges = 0;
  long long BoundaryEdges = 0;    ///< edges of one triangle: the mesh is open
  long long NonManifoldEdges = 0; ///< edges of three or more triangles
  long long DegenerateTriangles = 0;
  int Components = 0;
  bool Closed = false;
  bool Manifold = false;
  long long EulerCharacteristic = 0;
  int Genus = -1; ///< for a closed manifold mesh: (2 * components - chi) / 2; else -1
  double MinimumEdgeLength = 0.0;
  double MeanEdgeLength = 0.0;
  double MaximumEdgeLength = 0.0;
  double SurfaceArea = 0.0;

  Json ToJson() const;
  /// Problems that matter for the path (open, non-manifold, several components, degenerate).
  std::vector<std::string> Problems() const;
};

/// Analyses any triangle mesh.
SurfaceQuality AnalyzeSurface(vtkPolyData* mesh);

struct SurfaceResult
{
  vtkSmartPointer<vtkPolyData> Mesh;
  vtkSmartPointer<vtkPolyData> Decimated; ///< null when DecimatedTriangles is 0
  SurfaceQuality Quality;
  std::vector<std::string> Warnings;
};

/// Why `image` looks like a level set (lumen < 0) rather than a mask (lumen > 0), or nothing:
/// a floating-point image with values of both signs whose positive part is most of its voxels.
/// A mask's > 0 part is the organ, a small share of its volume; a level set's > 0 part is all
/// the rest (VMTK writes them so), and read as a mask it gives the box around the organ.
std::optional<std::string> DescribeLevelSet(vtkImageData* image);

/// Extracts the lumen surface of a mask or level-set image. Throws lumen::ParameterError for
/// bad parameters and lumen::Error when the image has no lumen (nothing at the iso-value).
SurfaceResult ExtractSurface(
  vtkImageData* image, const SurfaceParameters& parameters, const Progress& progress = {});

} // namespace surface
} // namespace lumen

#endif
