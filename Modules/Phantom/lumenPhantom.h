// The synthetic upper-GI phantom: one continuous lumen (esophagus beside a spine, the
// gastroesophageal junction, a J-shaped stomach with gastric folds, a narrow pylorus and the
// duodenal C-loop) built from an analytic centreline with a varying radius, so every test and
// the demo have exact ground truth: the lumen mask and the centreline in mm.
#ifndef lumenPhantom_h
#define lumenPhantom_h

#include "lumenJson.h"
#include "lumenProgress.h"

#include <vtkSmartPointer.h>

#include <array>
#include <filesystem>
#include <optional>
#include <string>

class vtkImageData;
class vtkPolyData;

namespace lumen
{
namespace phantom
{

/// Everything a user sets for `lumen phantom`; read from and written to JSON.
struct PhantomParameters
{
  std::string Size = "small";   ///< small (~96x96x128), medium (~256x256x200), large (~512x512x400)
  std::string Modality = "ct";  ///< ct (HU, int16) or rgb (uint8 x3, cryosection colours)
  unsigned int Seed = 1;        ///< noise seed; the same seed gives the same volume
  double NoiseHU = 20.0;        ///< Gaussian noise sigma (HU for CT, grey levels for RGB); >= 0
  std::optional<std::array<double, 3>> Spacing; ///< mm; default depends on Size (anisotropic)
  bool FluidLevel = false;      ///< gastric fluid below a horizontal level (CT: about +10 HU)

  /// Throws lumen::ParameterError naming the parameter.
  void Validate() const;
  Json ToJson() const;
  /// Strict: an unknown key or a wrong type is a ParameterError naming `context` and the key.
  static PhantomParameters FromJson(const Json& json, const std::string& context);
};

struct Phantom
{
  vtkSmartPointer<vtkImageData> Volume;     ///< CT (short, HU) or RGB (unsigned char x3)
  vtkSmartPointer<vtkImageData> Mask;       ///< unsigned char, 1 in the lumen (incl. fluid)
  vtkSmartPointer<vtkPolyData> Centerline;  ///< one polyline, mm, esophagus top -> duodenum end;
                                            ///< point data "Radius" (mm) and "ArcLength" (mm)
  Json Seeds;                               ///< see WritePhantom for the layout
  double AnalyticLumenVolumeMl = 0.0;       ///< the lumen's analytic volume
  PhantomParameters Parameters;
};

/// Generates the phantom; deterministic for given parameters. Reports progress; cancellable.
Phantom Generate(const PhantomParameters& parameters, const Progress& progress = {});

/// Writes volume.nrrd, truth-mask.nrrd, truth-centerline.vtp, seeds.json and phantom.json (the
/// effective parameters) into `folder`, all or nothing.
void WritePhantom(const Phantom& phantom, const std::filesystem::path& folder);

} // namespace phantom
} // namespace lumen

#endif
