// What a whole run does, as one struct that the CLI (`lumen run`, `--config`), run.json and the
// viewer share: the source (the built-in phantom or a user's volume) and each stage's parameter
// struct, owned by that stage's module with its own defaults and valid ranges.
#ifndef lumenRunParameters_h
#define lumenRunParameters_h

#include "lumenJson.h"
#include "lumenPath.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenSurface.h"
#include "lumenTextureStage.h"

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lumen
{
namespace pipeline
{

struct RunParameters
{
  std::string Source = "phantom"; ///< "phantom" or a volume (file or DICOM/slice folder)
  phantom::PhantomParameters Phantom;
  std::optional<std::array<double, 3>> StackSpacing; ///< for a folder of 2D slices
  std::string SeriesUid;                             ///< for a folder with several DICOM series
  segmentation::SegmentationParameters Segmentation; ///< seeds: from the phantom when empty
  surface::SurfaceParameters Surface;                ///< Input is "levelset" in a run
  path::PathParameters Path;
  texture::TextureStageParameters Texture;

  /// Not saved: the user chose the segmentation mode, so the phantom's own choice for its
  /// modality (cluster speed for colour, gas and fluid bands with a fluid level) is not applied.
  bool SegmentationModeChosen = false;

  RunParameters() { this->Surface.Input = "levelset"; }

  bool IsPhantom() const { return this->Source == "phantom"; }

  /// Throws lumen::ParameterError naming the parameter as "<section>.<key>" (e.g.
  /// "path.plane_spacing"), the key run.json holds it under. Seeds are not required here (a
  /// phantom brings its own); CheckSeeds says when a user's volume has none.
  void Validate() const;
  void CheckSeeds() const;

  Json ToJson() const;
  /// Strict: an unknown key or a wrong type is a ParameterError naming `context` and the key.
  static RunParameters FromJson(const Json& json, const std::string& context);
};

/// The organs a run (and the viewer's organ list) can be set up for.
std::vector<std::string> OrganNames();
/// Sets the segmentation's and the path's parameters for `organ` (SegmentationParameters::
/// ApplyOrgan, PathParameters::ApplyOrgan) and marks the segmentation mode as chosen, so a
/// phantom's own choice does not replace it. Throws lumen::ParameterError naming `name`.
void ApplyOrgan(
  RunParameters& parameters, const std::string& organ, const std::string& name = "organ");

/// The phantom that has a lumen of `organ`: "airway", "colon", or "upper-gi" for the esophagus,
/// the stomach and the duodenum (`lumen run phantom --organ ORGAN` generates it).
std::string PhantomOrgan(const std::string& organ);

/// A stage's section of a parameters file: `json[section]` when `json` is a whole run.json (it
/// has a "source" key), else `json` itself (a file of that stage's parameters alone). This is
/// how every single-stage command reads `--config run.json`.
const Json& StageSection(const Json& json, const char* section);

/// A stage's parameters from a `--config` file (its section of a run.json, or a file of its
/// own), or the defaults when `config` is empty. Errors name the file and section.
template <class P>
P ReadStageParameters(const std::filesystem::path& config, const char* section)
{
  if (config.empty())
  {
    return P();
  }
  return P::FromJson(StageSection(ReadJsonFile(config), section), config.string() + ": " + section);
}

} // namespace pipeline
} // namespace lumen

#endif
