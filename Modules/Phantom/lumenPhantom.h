// The synthetic phantoms with exact ground truth (the lumen mask and the centreline in mm), so
// every test and the demo can be measured. The upper-GI phantom (the default): one continuous
// lumen (esophagus beside a spine, the gastroesophageal junction, a J-shaped stomach with gastric
// folds, a narrow pylorus and the duodenal C-loop) built from an analytic centreline with a
// varying radius. The airway phantom: a bronchial tree in lung parenchyma; the colon phantom: a
// gas-distended colon with its flexures and haustral folds (lumenPhantomTubes.h).
#ifndef lumenPhantom_h
#define lumenPhantom_h

#include "lumenGeometry.h"
#include "lumenJson.h"
#include "lumenProgress.h"

#include <vtkImageData.h> // complete types: a Phantom is copied and moved by value
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>

namespace lumen
{
namespace phantom
{

/// Everything a user sets for `lumen phantom`; read from and written to JSON.
struct PhantomParameters
{
  std::string Organ = "upper-gi"; ///< upper-gi, airway or colon
  std::string Size = "small";  ///< small (~96x96x128), medium (~256x256x200), large (~512x512x400)
  std::string Modality = "ct"; ///< ct (HU, int16) or rgb (uint8 x3, cryosection colours)
  unsigned int Seed = 1;       ///< noise seed; the same seed gives the same volume
  double NoiseHU = 20.0;       ///< Gaussian noise sigma (HU for CT, grey levels for RGB); >= 0
  std::optional<std::array<double, 3>> Spacing; ///< mm; default depends on Size (anisotropic)
  bool FluidLevel = false; ///< gastric fluid below a horizontal level (CT: about +10 HU)
  bool Collapsed = false;  ///< colon only: two partly collapsed stretches (a 3 mm gas channel)

  /// Throws lumen::ParameterError naming the parameter.
  void Validate() const;
  /// Each check throws lumen::ParameterError naming `name` (a JSON key or a command-line flag).
  static void CheckOrgan(const std::string& organ, const std::string& name);
  static void CheckSize(const std::string& size, const std::string& name);
  static void CheckModality(const std::string& modality, const std::string& name);
  static void CheckNoise(double noise, const std::string& name);
  /// Spacing: finite, in [0.1, 10] mm, and a grid of at most MaxVoxels voxels over the organ's
  /// field of view.
  static void CheckSpacing(const std::array<double, 3>& spacing, const std::string& name,
    const std::string& organ = "upper-gi");
  static constexpr double MaxVoxels = 1.5e9;
  Json ToJson() const;
  /// Strict: an unknown key or a wrong type is a ParameterError naming `context` and the key.
  static PhantomParameters FromJson(const Json& json, const std::string& context);
};

struct Phantom
{
  vtkSmartPointer<vtkImageData> Volume; ///< CT (short, HU) or RGB (unsigned char x3)
  vtkSmartPointer<vtkImageData> Mask;   ///< unsigned char, 1 in the lumen (incl. fluid)
  /// Upper GI: one polyline, mm, esophagus top -> duodenum end, point data "Radius" (mm) and
  /// "ArcLength" (mm). Airway and colon: one polyline per branch (the colon has one), a child's
  /// first point its parent's last, point data "Radius", "ArcLength" (from the start along the
  /// route) and "BranchId", cell data "BranchId" and "Generation".
  vtkSmartPointer<vtkPolyData> Centerline;
  /// Suggested seeds: {"start", "end", "seeds": [...], "segments": [...]}; each point has
  /// "name", "point" (mm), "index" (voxel), "radius" (mm, a ball safely inside the lumen) and
  /// "arc_length" (mm along the centreline); segments have "name", "begin" and "end" (mm). The
  /// airway adds "branches" (id, name, parent, generation, radius, wall, length, begin, end,
  /// children); its end is the tip farthest from the start along the tree.
  Json Seeds;
  /// Upper GI: the lumen's analytic volume. Airway and colon: the truth mask's volume (the union
  /// of round cones has no closed form).
  double AnalyticLumenVolumeMl = 0.0;
  PhantomParameters Parameters;
};

/// The phantom's field of view is the same for every size (230.4 x 230.4 x 400 mm, centred on
/// FieldOfViewCentre, identity direction): Size picks the default spacing (small 2.4 x 2.4 x
/// 3.125 mm: 96 x 96 x 128; medium 0.9 x 0.9 x 2.0: 256 x 256 x 200; large 0.45 x 0.45 x 1.0:
/// 512 x 512 x 400) and Spacing, when given, replaces it (the grid then covers the same field).
constexpr std::array<double, 3> FieldOfView{ 230.4, 230.4, 400.0 };
constexpr std::array<double, 3> FieldOfViewCentre{ 10.0, -20.0, -150.0 };
/// The organ's field of view (mm), centred on FieldOfViewCentre too: the upper GI's FieldOfView;
/// the airway's and the colon's, their walls' bounding box with a margin (OrganMargin) each side.
std::array<double, 3> FieldOfViewOf(const std::string& organ);
constexpr double OrganMargin = 12.0;
/// Upper GI as above; airway: small 1.0 mm, medium 0.6, large 0.4 (isotropic); colon: small
/// 2.5 mm, medium 1.25, large 0.8.
std::array<double, 3> DefaultSpacing(
  const std::string& size, const std::string& organ = "upper-gi");
/// The voxel grid the parameters give (origin: the first voxel's centre, LPS mm).
ImageGeometry GetGrid(const PhantomParameters& parameters);

/// Generates the phantom; deterministic for given parameters (the same bytes on any number of
/// threads). `threads`: the threads that fill the slices (0: all cores). Reports progress;
/// cancellable.
Phantom Generate(
  const PhantomParameters& parameters, const Progress& progress = {}, unsigned int threads = 0);

/// Writes volume.nrrd, truth-mask.nrrd, truth-centerline.vtp, seeds.json and phantom.json (the
/// effective parameters) into `folder`, all or nothing.
void WritePhantom(const Phantom& phantom, const std::filesystem::path& folder);

} // namespace phantom
} // namespace lumen

#endif
