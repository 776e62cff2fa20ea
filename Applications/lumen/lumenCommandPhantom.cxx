// `lumen phantom`: a synthetic phantom (upper GI, airway or colon) with its ground truth (mask,
// centreline, seeds),
// written all or nothing. Flags override the values of --config (a phantom.json).
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenPhantom.h"

#include <vtkImageData.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace fs = std::filesystem;

namespace lumen
{
namespace cli
{
namespace
{

struct PhantomOptions
{
  std::string Out;
  std::string Config;
  std::string Organ;
  std::string Size;
  std::string Modality;
  std::string Spacing;
  std::optional<unsigned int> Seed;
  std::optional<double> Noise;
  bool FluidLevel = false;
  bool Collapsed = false;
};

const char* const OutputNames[] = { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp",
  "seeds.json", "phantom.json" };

void Run(const PhantomOptions& options)
{
  phantom::PhantomParameters parameters;
  std::vector<fs::path> inputs;
  if (!options.Config.empty())
  {
    parameters = phantom::PhantomParameters::FromJson(ReadJsonFile(options.Config), options.Config);
    inputs.push_back(options.Config);
  }
  if (!options.Organ.empty())
  {
    phantom::PhantomParameters::CheckOrgan(options.Organ, "--organ");
    parameters.Organ = options.Organ;
  }
  if (!options.Size.empty())
  {
    phantom::PhantomParameters::CheckSize(options.Size, "--size");
    parameters.Size = options.Size;
  }
  if (!options.Modality.empty())
  {
    phantom::PhantomParameters::CheckModality(options.Modality, "--modality");
    parameters.Modality = options.Modality;
  }
  if (options.Seed)
  {
    parameters.Seed = *options.Seed;
  }
  if (options.Noise)
  {
    phantom::PhantomParameters::CheckNoise(*options.Noise, "--noise");
    parameters.NoiseHU = *options.Noise;
  }
  if (!options.Spacing.empty())
  {
    const auto spacing = ParseTriple(options.Spacing, "--spacing");
    phantom::PhantomParameters::CheckSpacing(spacing, "--spacing", parameters.Organ);
    parameters.Spacing = spacing;
  }
  if (options.FluidLevel)
  {
    parameters.FluidLevel = true;
  }
  if (options.Collapsed)
  {
    parameters.Collapsed = true;
  }
  parameters.Validate();

  const fs::path out = options.Out;
  for (const char* name : OutputNames)
  {
    CheckOutputNotInput(out / name, inputs);
  }

  phantom::Phantom result;
  {
    ProgressPrinter printer("phantom");
    result = phantom::Generate(parameters, printer.GetProgress());
    printer.Finish();
  }
  phantom::WritePhantom(result, out);

  const int* dims = result.Volume->GetDimensions();
  const double* spacing = result.Volume->GetSpacing();
  std::cout << "Phantom (" << parameters.Organ << ", " << parameters.Size << ", "
            << parameters.Modality << ", " << dims[0] << " x " << dims[1] << " x " << dims[2]
            << " voxels of " << spacing[0] << " x " << spacing[1] << " x " << spacing[2]
            << " mm, lumen " << static_cast<int>(result.AnalyticLumenVolumeMl + 0.5) << " ml) in "
            << out.string() << "/" << std::endl;
  const char* const what[] = { "the volume", "ground-truth lumen mask (1 = lumen)",
    parameters.Organ == "upper-gi" ? "ground-truth centreline (mm, Radius and ArcLength)"
                                   : "ground-truth centreline per branch (mm, BranchId, Radius)",
    "suggested seeds and the path's two ends",
    "the parameters (lumen phantom --config phantom.json)" };
  for (size_t i = 0; i < std::size(OutputNames); ++i)
  {
    const std::string name = OutputNames[i];
    std::cout << "  " << name << std::string(22 - name.size(), ' ') << what[i] << std::endl;
  }
}

} // namespace

Command AddPhantomCommand(CLI::App& parent)
{
  auto options = std::make_shared<PhantomOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("phantom",
    "Generate a synthetic phantom (the upper GI tract, a bronchial tree or a colon) with its "
    "ground truth: volume.nrrd, truth-mask.nrrd, truth-centerline.vtp, seeds.json, phantom.json");
  app->add_option("-o,--out", options->Out, "Output folder (created if missing)")->required();
  app->add_option("--organ", options->Organ,
    "upper-gi (esophagus, stomach, duodenum), airway (bronchial tree, 4 generations, in lung "
    "parenchyma) or colon (1.2 m, flexures, haustral folds); default upper-gi");
  app->add_option("--size", options->Size,
    "small (96x96x128), medium (256x256x200) or large (512x512x400); default small. Airway: "
    "1.0, 0.6 or 0.4 mm voxels; colon: 2.5, 1.25 or 0.8 mm");
  app->add_option("--modality", options->Modality,
    "ct (int16 HU) or rgb (uint8 colours of a cryosection); default ct");
  app->add_option("--seed", options->Seed, "Noise seed (the same seed gives the same bytes)");
  app->add_option(
    "--noise", options->Noise, "Noise sigma (HU, or grey levels for rgb); default 20");
  app->add_option("--spacing", options->Spacing,
    "Voxel spacing sx,sy,sz (mm) over the same field of view; default by size");
  app->add_flag("--fluid-level", options->FluidLevel,
    "Gastric fluid (+10 HU) in the dependent (posterior) part of the stomach");
  app->add_flag("--collapsed", options->Collapsed,
    "Colon: a stretch of the sigmoid and of the descending colon collapsed to a 3 mm gas channel");
  app->add_option("--config", options->Config, "phantom.json to start from (flags override it)");
  SetExample(app, "lumen phantom --out phantom-out --size medium --seed 7 --fluid-level");
  command.App = app;
  command.Run = [options] { Run(*options); };
  return command;
}

} // namespace cli
} // namespace lumen
