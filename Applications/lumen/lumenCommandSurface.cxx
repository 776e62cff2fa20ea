// lumen surface: the lumen surface of a mask or level-set volume, a decimated model-view copy
// and a quality report (also printed as JSON).
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenMeshIO.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenPipeline.h"
#include "lumenSurface.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <filesystem>
#include <iostream>
#include <memory>

namespace
{
using lumen::surface::SurfaceParameters;

struct SurfaceOptions
{
  SurfaceOptions(CLI::App* app)
    : Flags(app)
  {
  }
  std::string Volume;
  std::string Out;
  std::string Config;
  std::string Seed;
  double Iso = 0.0;
  bool LevelSet = false;
  bool Mask = false;
  lumen::cli::ParameterFlags<SurfaceParameters> Flags;
};

/// --config (a run.json or the surface's own parameters), then the flags given.
SurfaceParameters EffectiveParameters(const SurfaceOptions& options, const CLI::Option* iso)
{
  SurfaceParameters parameters =
    lumen::pipeline::ReadStageParameters<SurfaceParameters>(options.Config, "surface");
  options.Flags.Apply(parameters);
  if (options.LevelSet && options.Mask)
  {
    throw lumen::ParameterError("--mask: give --mask or --levelset, not both");
  }
  if (options.LevelSet)
  {
    parameters.Input = "levelset";
  }
  if (options.Mask)
  {
    parameters.Input = "mask";
  }
  if (iso->count() > 0)
  {
    parameters.IsoValue = options.Iso;
  }
  if (!options.Seed.empty())
  {
    parameters.Seed = lumen::ParsePoint(options.Seed, "--seed");
  }
  parameters.Validate();
  return parameters;
}
} // namespace

lumen::cli::Command lumen::cli::AddSurfaceCommand(CLI::App& parent)
{
  Command command;
  CLI::App* app =
    parent.add_subcommand("surface", "Extract the lumen surface from a mask or a level set");
  auto options = std::make_shared<SurfaceOptions>(app);
  command.App = app;
  app->add_option("volume", options->Volume, "Mask (lumen > 0) or level set (lumen < 0) volume")
    ->required();
  app
    ->add_option("--out", options->Out,
      "Surface to write (.vtp, .vtk, .stl, .obj, .ply); <name>-model.<ext> (decimated) and "
      "<name>-quality.json go beside it")
    ->required();
  app->add_option("--config", options->Config,
    "Parameters JSON: a run.json (its 'surface' section) or a surface's own parameters; flags "
    "win");
  RecordFlag(app, "input",
    app->add_flag("--levelset", options->LevelSet,
      "The volume is a level set (zero crossing, lumen < 0); found by itself for a float volume "
      "that is mostly > 0 with values < 0"));
  app->add_flag("--mask", options->Mask,
    "The volume is a mask (lumen > 0) even when it looks like a level set");
  CLI::Option* iso =
    app->add_option("--iso", options->Iso, "Iso-value (default 0.5 for a mask, 0 for a level set)");
  RecordFlag(app, "iso", iso);
  RecordFlag(app, "seed",
    app->add_option("--seed", options->Seed, "Keep the surface component nearest x,y,z (mm)"));
  options->Flags.Add("--smoothing", &SurfaceParameters::SmoothingIterations, "smoothing",
    "Windowed-sinc smoothing iterations (0: none)");
  options->Flags.Add(
    "--pass-band", &SurfaceParameters::PassBand, "pass_band", "Windowed-sinc pass band (0, 2]");
  options->Flags.Add("--model-triangles", &SurfaceParameters::DecimatedTriangles, "model_triangles",
    "Triangles of the decimated model-view copy (0: none)");
  SetExample(app, "lumen surface phantom/truth-mask.nrrd --out surface.vtp");

  command.Run = [options, iso]
  {
    const SurfaceParameters parameters = EffectiveParameters(*options, iso);
    const std::filesystem::path out(options->Out);
    if (!lumen::io::IsMeshPath(out) || out.extension() == ".3ds")
    {
      throw lumen::ParameterError("--out: not a mesh format Lumen writes: '" + options->Out + "'");
    }
    const std::filesystem::path volume(options->Volume);
    const std::string stem = out.stem().string();
    const std::string modelName = stem + "-model" + out.extension().string();
    const std::filesystem::path folder =
      out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
    std::vector<std::filesystem::path> inputs{ volume };
    if (!options->Config.empty())
    {
      inputs.emplace_back(options->Config);
    }
    for (const auto& name : { out.filename().string(), modelName, stem + "-quality.json" })
    {
      lumen::CheckOutputNotInput(folder / name, inputs);
    }
    ProgressPrinter printer("surface");
    vtkSmartPointer<vtkImageData> image =
      lumen::io::ReadVolume(volume, {}, printer.GetProgress().Sub(0.0, 0.3, "reading"));
    // A level set read as a mask gives the box around the organ: a plainly wrong surface.
    SurfaceParameters effective = parameters;
    if (effective.Input == "mask" && !options->Mask)
    {
      if (const auto why = lumen::surface::DescribeLevelSet(image))
      {
        lumen::log::Warning("surface: " + options->Volume + " is " + *why +
          ": extracting its zero crossing as with --levelset (--mask reads it as a mask)");
        effective.Input = "levelset";
        if (iso->count() == 0)
        {
          effective.IsoValue.reset();
        }
      }
    }
    lumen::surface::SurfaceResult result;
    try
    {
      result = lumen::surface::ExtractSurface(
        image, effective, printer.GetProgress().Sub(0.3, 1.0, "extracting"));
    }
    catch (const lumen::ParameterError& e)
    {
      throw lumen::ParameterError(options->Volume + ": " + e.what());
    }
    catch (const lumen::Error& e)
    {
      throw lumen::Error(options->Volume + ": " + e.what());
    }
    printer.Finish();
    for (const std::string& w : result.Warnings)
    {
      lumen::log::Warning("surface: " + w);
    }
    for (const std::string& p : result.Quality.Problems())
    {
      lumen::log::Warning("surface: " + p);
    }
    lumen::Json report{ { "volume", volume.filename().string() },
      { "parameters", effective.ToJson() }, { "surface", result.Quality.ToJson() } };
    lumen::OutputTransaction transaction(folder, inputs);
    lumen::io::WriteMesh(result.Mesh, transaction.Stage(out.filename().string()));
    if (result.Decimated)
    {
      lumen::io::WriteMesh(result.Decimated, transaction.Stage(modelName));
      report["model"] = lumen::surface::AnalyzeSurface(result.Decimated).ToJson();
    }
    lumen::WriteJsonFile(transaction.Stage(stem + "-quality.json"), report);
    transaction.Commit();
    std::cout << report.dump(2) << std::endl;
  };
  return command;
}
