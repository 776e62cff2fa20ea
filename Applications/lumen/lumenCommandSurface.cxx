// lumen surface: the lumen surface of a mask or level-set volume, a decimated model-view copy
// and a quality report (also printed as JSON).
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenMeshIO.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenSurface.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <filesystem>
#include <iostream>
#include <memory>

namespace
{
struct SurfaceOptions
{
  std::string Volume;
  std::string Out;
  std::string Seed;
  double Iso = 0.0;
  bool LevelSet = false;
  lumen::surface::SurfaceParameters Parameters;
};
} // namespace

lumen::cli::Command lumen::cli::AddSurfaceCommand(CLI::App& parent)
{
  auto options = std::make_shared<SurfaceOptions>();
  Command command;
  CLI::App* app =
    parent.add_subcommand("surface", "Extract the lumen surface from a mask or a level set");
  command.App = app;
  app->add_option("volume", options->Volume, "Mask (lumen > 0) or level set (lumen < 0) volume")
    ->required();
  app
    ->add_option("--out", options->Out,
      "Surface to write (.vtp, .vtk, .stl, .obj, .ply); <name>-model.<ext> (decimated) and "
      "<name>-quality.json go beside it")
    ->required();
  app->add_flag("--levelset", options->LevelSet, "The volume is a level set (zero crossing)");
  CLI::Option* iso =
    app->add_option("--iso", options->Iso, "Iso-value (default 0.5 for a mask, 0 for a level set)");
  app->add_option("--seed", options->Seed, "Keep the surface component nearest x,y,z (mm)");
  app->add_option("--smoothing", options->Parameters.SmoothingIterations,
    "Windowed-sinc smoothing iterations (0: none)");
  app->add_option("--pass-band", options->Parameters.PassBand, "Windowed-sinc pass band (0, 2]");
  app->add_option("--model-triangles", options->Parameters.DecimatedTriangles,
    "Triangles of the decimated model-view copy (0: none)");
  SetExample(app, "lumen surface phantom/truth-mask.nrrd --out surface.vtp");

  command.Run = [options, iso]
  {
    lumen::surface::SurfaceParameters parameters = options->Parameters;
    parameters.Input = options->LevelSet ? "levelset" : "mask";
    if (iso->count() > 0)
    {
      parameters.IsoValue = options->Iso;
    }
    if (!options->Seed.empty())
    {
      parameters.Seed = lumen::ParsePoint(options->Seed, "--seed");
    }
    parameters.Validate();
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
    for (const auto& name : { out.filename().string(), modelName, stem + "-quality.json" })
    {
      lumen::CheckOutputNotInput(folder / name, { volume });
    }
    ProgressPrinter printer("surface");
    vtkSmartPointer<vtkImageData> image =
      lumen::io::ReadVolume(volume, {}, printer.GetProgress().Sub(0.0, 0.3, "reading"));
    lumen::surface::SurfaceResult result;
    try
    {
      result = lumen::surface::ExtractSurface(
        image, parameters, printer.GetProgress().Sub(0.3, 1.0, "extracting"));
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
      { "parameters", parameters.ToJson() }, { "surface", result.Quality.ToJson() } };
    lumen::OutputTransaction transaction(folder, { volume });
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
