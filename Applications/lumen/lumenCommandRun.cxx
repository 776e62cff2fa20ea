// `lumen run`: the main job, from a source volume (the built-in phantom or a file) through every
// stage that exists, into one output folder, with the effective parameters saved beside the
// results so `lumen run --config DIR/run.json` reproduces it.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenPhantom.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <iostream>
#include <memory>

namespace fs = std::filesystem;

namespace lumen
{
namespace cli
{
namespace
{

/// What `lumen run` does, as one struct the CLI, `--config` and run.json share.
struct RunParameters
{
  std::string Source = "phantom"; ///< "phantom" or a volume (file or DICOM/slice folder)
  phantom::PhantomParameters Phantom;
  std::optional<std::array<double, 3>> StackSpacing; ///< for a folder of 2D slices
  std::string SeriesUid;                             ///< for a folder with several DICOM series

  Json ToJson() const
  {
    Json j;
    j["source"] = this->Source;
    if (this->Source == "phantom")
    {
      j["phantom"] = this->Phantom.ToJson();
    }
    if (this->StackSpacing)
    {
      j["stack_spacing"] = *this->StackSpacing;
    }
    if (!this->SeriesUid.empty())
    {
      j["series"] = this->SeriesUid;
    }
    return j;
  }

  static RunParameters FromJson(const Json& j, const std::string& context)
  {
    CheckKnownKeys(j, { "source", "phantom", "stack_spacing", "series" }, context);
    RunParameters p;
    ReadIfPresent(j, "source", p.Source, context);
    if (j.contains("phantom"))
    {
      p.Phantom = phantom::PhantomParameters::FromJson(j["phantom"], context + ": phantom");
    }
    if (j.contains("stack_spacing"))
    {
      std::array<double, 3> spacing{};
      ReadIfPresent(j, "stack_spacing", spacing, context);
      p.StackSpacing = spacing;
    }
    ReadIfPresent(j, "series", p.SeriesUid, context);
    return p;
  }
};

struct RunOptions
{
  std::string Source;
  std::string Out = "lumen-out";
  std::string Config;
  std::string Size;
  std::string Modality;
  std::string Spacing;
  std::string StackSpacing;
  std::string Series;
  std::optional<unsigned int> Seed;
  std::optional<double> Noise;
  bool FluidLevel = false;
};

void PrintSummary(const fs::path& folder, const std::vector<std::pair<std::string, std::string>>& files)
{
  std::cout << "Results in " << folder.string() << "/" << std::endl;
  for (const auto& [name, what] : files)
  {
    std::cout << "  " << name << std::string(name.size() < 22 ? 22 - name.size() : 1, ' ') << what
              << std::endl;
  }
}

void Run(const RunOptions& options)
{
  RunParameters parameters;
  if (!options.Config.empty())
  {
    parameters = RunParameters::FromJson(ReadJsonFile(options.Config), options.Config);
  }
  if (!options.Source.empty())
  {
    parameters.Source = options.Source;
  }
  // Flags override the configuration file.
  if (!options.Size.empty())
  {
    parameters.Phantom.Size = options.Size;
  }
  if (!options.Modality.empty())
  {
    parameters.Phantom.Modality = options.Modality;
  }
  if (options.Seed)
  {
    parameters.Phantom.Seed = *options.Seed;
  }
  if (options.Noise)
  {
    parameters.Phantom.NoiseHU = *options.Noise;
  }
  if (!options.Spacing.empty())
  {
    parameters.Phantom.Spacing = ParseTriple(options.Spacing, "--spacing");
  }
  if (options.FluidLevel)
  {
    parameters.Phantom.FluidLevel = true;
  }
  if (!options.StackSpacing.empty())
  {
    parameters.StackSpacing = ParseTriple(options.StackSpacing, "--stack-spacing");
  }
  if (!options.Series.empty())
  {
    parameters.SeriesUid = options.Series;
  }

  const fs::path out = options.Out;
  std::vector<fs::path> inputs;
  if (!options.Config.empty())
  {
    inputs.push_back(options.Config);
  }

  if (parameters.Source == "phantom")
  {
    parameters.Phantom.Validate();
    for (const char* name : { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp",
           "seeds.json", "phantom.json", "run.json" })
    {
      CheckOutputNotInput(out / name, inputs);
    }
    phantom::Phantom result;
    {
      ProgressPrinter printer("phantom");
      result = phantom::Generate(parameters.Phantom, printer.GetProgress());
      printer.Finish();
    }
    phantom::WritePhantom(result, out);
    WriteJsonFile(out / "run.json", parameters.ToJson());
    const auto& size = result.Parameters.Size;
    PrintSummary(out,
      { { "volume.nrrd", "phantom " + parameters.Phantom.Modality + " volume (" + size + ")" },
        { "truth-mask.nrrd", "ground-truth lumen mask" },
        { "truth-centerline.vtp", "ground-truth centreline (mm)" },
        { "seeds.json", "suggested seeds and the path's two ends" },
        { "phantom.json", "phantom parameters" },
        { "run.json", "this run's parameters (lumen run --config run.json)" } });
    return;
  }

  // A user's volume: read it (any supported form) and bring it into the run folder.
  const fs::path source = parameters.Source;
  inputs.push_back(source);
  io::VolumeReadOptions readOptions;
  readOptions.StackSpacing = parameters.StackSpacing;
  readOptions.SeriesUid = parameters.SeriesUid;
  vtkSmartPointer<vtkImageData> volume;
  {
    ProgressPrinter printer("read");
    volume = io::ReadVolume(source, readOptions, printer.GetProgress());
    printer.Finish();
  }
  CheckOutputNotInput(out / "volume.nrrd", inputs);
  CheckOutputNotInput(out / "run.json", inputs);
  OutputTransaction transaction(out, inputs);
  io::WriteVolume(volume, transaction.Stage("volume.nrrd"));
  WriteJsonFile(transaction.Stage("run.json"), parameters.ToJson());
  transaction.Commit();
  PrintSummary(out,
    { { "volume.nrrd", "the source volume in the run's working format" },
      { "run.json", "this run's parameters (lumen run --config run.json)" } });
}

} // namespace

Command AddRunCommand(CLI::App& parent)
{
  auto options = std::make_shared<RunOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("run", "Run the whole pipeline on the phantom or a volume");
  app->add_option("source", options->Source,
    "'phantom' (the built-in phantom) or a volume: NRRD, MetaImage, NIfTI, a DICOM folder or a "
    "folder of 2D slices");
  app->add_option("-o,--out", options->Out, "Output folder (created if missing)")
    ->capture_default_str();
  app->add_option("--config", options->Config, "JSON file of the run's parameters (as run.json)");
  app->add_option("--size", options->Size, "Phantom size: small, medium or large");
  app->add_option("--modality", options->Modality, "Phantom modality: ct or rgb");
  app->add_option("--seed", options->Seed, "Phantom noise seed");
  app->add_option("--noise", options->Noise, "Phantom noise sigma (HU)");
  app->add_option("--spacing", options->Spacing, "Phantom voxel spacing sx,sy,sz (mm)");
  app->add_flag("--fluid-level", options->FluidLevel, "Phantom: gastric fluid below a level");
  app->add_option("--stack-spacing", options->StackSpacing,
    "Spacing sx,sy,sz (mm) of a folder of 2D slices");
  app->add_option("--series", options->Series, "SeriesInstanceUID in a folder of several series");
  SetExample(app, "lumen run phantom --out lumen-out --size medium");
  command.App = app;
  command.Run = [options] { Run(*options); };
  return command;
}

} // namespace cli
} // namespace lumen
