// The synthetic upper-GI phantom: one continuous lumen (esophagus beside a spine, the
// gastroesophageal junction, a J-shaped stomach with gastric folds, a narrow pylorus and the
// duodenal C-loop) built from an analytic centreline with a varying radius, so every test and
// the demo have exact ground truth: the lumen mask and the centreline in mm.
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
  std::string Size = "small";  ///< small (~96x96x128), medium (~256x256x200), large (~512x512x400)
  std::string Modality = "ct"; ///< ct (HU, int16) or rgb (uint8 x3, cryosection colours)
  unsigned int Seed = 1;       ///< noise seed; the same seed gives the same volume
  double NoiseHU = 20.0;       ///< Gaussian noise sigma (HU for CT, grey levels for RGB); >= 0
  std::optional<std::array<double, 3>> Spacing; ///< mm; default depends on Size (anisotropic)
  bool FluidLevel = false; ///< gastric fluid below a horizontal level (CT: about +10 HU)

  /// Throws lumen::ParameterError naming the parameter.
  void Validate() const;
  /// Each check throws lumen::ParameterError naming `name` (a JSON key or a command-line flag).
  static void CheckSize(const std::string& size, const std::string& name);
  static void CheckModality(const std::string& modality, const std::string& name);
  static void CheckNoise(double noise, const std::string& name);
  /// Spacing: finite, in [0.1, 10] mm, and a grid of at most MaxVoxels voxels.
  static void CheckSpacing(const std::array<double, 3>& spacing, const std::string& name);
  static constexpr double MaxVoxels = 1.5e9;
  Json ToJson() const;
  /// Strict: an unknown key or a wrong type is a ParameterError naming `context` and the key.
  static PhantomParameters FromJson(const Json& json, const std::string& context);
};

struct Phantom
{
  vtkSmartPointer<vtkImageData> Volume;    ///< CT (short, HU) or RGB (unsigned char x3)
  vtkSmartPointer<vtkImageData> Mask;      ///< unsigned char, 1 in the lumen (incl. fluid)
  vtkSmartPointer<vtkPolyData> Centerline; ///< one polyline, mm, esophagus top -> duodenum end;
                                           ///< point data "Radius" (mm) and "ArcLength" (mm)
  /// Suggested seeds: {"start", "end", "seeds": [...], "segments": [...]}; each point has
  /// "name", "point" (mm), "index" (voxel), "radius" (mm, a ball safely inside the lumen) and
  /// "arc_length" (mm along the centreline); segments have "name", "begin" and "end" (mm).
  Json Seeds;
  double AnalyticLumenVolumeMl = 0.0; ///< the lumen's analytic volume
  PhantomParameters Parameters;
};

/// The phantom's field of view is the same for every size (230.4 x 230.4 x 400 mm, centred on
/// FieldOfViewCentre, identity direction): Size picks the default spacing (small 2.4 x 2.4 x
/// 3.125 mm: 96 x 96 x 128; medium 0.9 x 0.9 x 2.0: 256 x 256 x 200; large 0.45 x 0.45 x 1.0:
/// 512 x 512 x 400) and Spacing, when given, replaces it (the grid then covers the same field).
constexpr std::array<double, 3> FieldOfView{ 230.4, 230.4, 400.0 };
constexpr std::array<double, 3> FieldOfViewCentre{ 10.0, -20.0, -150.0 };
std::array<double, 3> DefaultSpacing(const std::string& size);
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
