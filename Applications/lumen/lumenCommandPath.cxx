// lumen path: the automated walk-through path on a lumen surface (slice centroids -> B-spline
// that stays inside), written with its centroids and a JSON report beside it.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenMeshCheck.h"
#include "lumenMeshIO.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenPath.h"
#include "lumenPipeline.h"

#include <vtkPolyData.h>

#include <filesystem>
#include <iostream>
#include <memory>

namespace
{
using lumen::path::PathParameters;

struct PathOptions
{
  PathOptions(CLI::App* app)
    : Flags(app)
  {
  }
  std::string Mesh;
  std::string Out;
  std::string Config;
  std::string Start;
  std::string End;
  std::string Target;
  std::string Seeds;
  lumen::cli::ParameterFlags<PathParameters> Flags;
};

std::array<double, 3> SeedPoint(const lumen::Json& seeds, const char* key, const std::string& file)
{
  if (!seeds.contains(key) || !seeds[key].is_object() || !seeds[key].contains("point"))
  {
    throw lumen::ParameterError(file + ": no '" + key + ".point' (expected a phantom seeds.json)");
  }
  std::array<double, 3> p{};
  lumen::ReadIfPresent(seeds[key], "point", p, file + ": " + key);
  return p;
}

/// --config (a run.json or the path's own parameters), then the flags given.
PathParameters EffectiveParameters(const PathOptions& options)
{
  PathParameters parameters =
    lumen::pipeline::ReadStageParameters<PathParameters>(options.Config, "path");
  options.Flags.Apply(parameters);
  if (!options.Seeds.empty())
  {
    const lumen::Json seeds = lumen::ReadJsonFile(options.Seeds);
    parameters.Start = SeedPoint(seeds, "start", options.Seeds);
    parameters.End = SeedPoint(seeds, "end", options.Seeds);
  }
  if (!options.Start.empty())
  {
    parameters.Start = lumen::ParsePoint(options.Start, "--start");
  }
  if (!options.End.empty())
  {
    parameters.End = lumen::ParsePoint(options.End, "--end");
  }
  if (!options.Target.empty())
  {
    parameters.Target = lumen::ParsePoint(options.Target, "--target");
  }
  parameters.Validate();
  return parameters;
}
} // namespace

lumen::cli::Command lumen::cli::AddPathCommand(CLI::App& parent)
{
  Command command;
  CLI::App* app = parent.add_subcommand(
    "path", "Compute the walk-through path inside a lumen surface (slice centroids + B-spline)");
  auto options = std::make_shared<PathOptions>(app);
  command.App = app;
  app->add_option("mesh", options->Mesh, "Lumen surface (.vtp, .vtk, .stl, .obj, .ply)")
    ->required();
  app
    ->add_option("--out", options->Out,
      "Path polyline to write (.vtp); <name>-centroids.vtp and <name>-path.json go beside it")
    ->required();
  app->add_option("--config", options->Config,
    "Parameters JSON: a run.json (its 'path' section) or a path's own parameters; flags win");
  auto& flags = options->Flags;
  flags.Add("--planes", &PathParameters::Planes, "planes",
    "Plane family: adaptive (perpendicular to the running path; along the distance map's route "
    "on a branching lumen), route (along that route on a tube too) or axis (the report's "
    "parallel planes, for comparison)");
  flags.Add("--spacing", &PathParameters::PlaneSpacing, "plane_spacing",
    "Distance between planes (mm); coarser spacings are tried when the path does not stay "
    "inside the lumen");
  flags.Add("--degree", &PathParameters::Degree, "degree", "B-spline degree (1-7)");
  flags.Add("--controls", &PathParameters::NumberOfControlPoints, "control_points",
    "Number of control points (0: one per three centroids)");
  flags.Add("--step", &PathParameters::Step, "step", "Arc-length step of the output (mm)");
  flags.Add("--clearance", &PathParameters::MinimumClearanceRatio, "clearance",
    "Clearance every sample needs, as a fraction of the local lumen radius");
  flags.Add("--refinements", &PathParameters::MaximumRefinements, "refinements",
    "Refinement rounds before a path that leaves the lumen is an error");
  RecordFlag(app, "start",
    app->add_option("--start", options->Start, "First point x,y,z (mm, inside the lumen)"));
  RecordFlag(
    app, "end", app->add_option("--end", options->End, "Last point x,y,z (mm, inside the lumen)"));
  RecordFlag(app, "target",
    app->add_option("--target", options->Target,
      "Route to the branch whose wall comes nearest x,y,z (mm, outside the lumen: a nodule) "
      "and end there; the distance is reported"));
  flags.AddSwitch("--all-branches", &PathParameters::AllBranches, true, "all_branches",
    "Branching lumen: one path per branch tip, one polyline each with a BranchId cell array");
  flags.AddSwitch("--strict", &PathParameters::Strict, true, "strict",
    "A path inside the lumen that misses --clearance is an error (default: a warning)");
  app->add_option("--seeds", options->Seeds,
    "seeds.json with 'start' and 'end' points (as `lumen phantom` writes)");
  flags.AddSwitch("--allow-outside", &PathParameters::AllowOutside, true, "allow_outside",
    "Write a path even where it leaves the lumen (a warning; for comparing plane families)");
  SetExample(app, "lumen path surface.vtp --out path.vtp --seeds phantom/seeds.json");

  command.Run = [options]
  {
    PathParameters parameters = EffectiveParameters(*options);
    const std::filesystem::path out(options->Out);
    if (out.extension() != ".vtp")
    {
      throw lumen::ParameterError("--out: the path is written as .vtp, got '" + options->Out + "'");
    }
    const std::filesystem::path mesh(options->Mesh);
    std::vector<std::filesystem::path> inputs{ mesh };
    for (const std::string& file : { options->Seeds, options->Config })
    {
      if (!file.empty())
      {
        inputs.emplace_back(file);
      }
    }
    const std::string stem = out.stem().string();
    const std::filesystem::path folder =
      out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
    for (const auto& name :
      { out.filename().string(), stem + "-centroids.vtp", stem + "-path.json" })
    {
      lumen::CheckOutputNotInput(folder / name, inputs);
    }
    lumen::mesh::MeshCheckReport check;
    vtkSmartPointer<vtkPolyData> surface =
      lumen::mesh::CheckSurfaceMesh(lumen::io::ReadMesh(mesh), options->Mesh, &check);
    ProgressPrinter printer("path");
    lumen::path::PathResult result;
    try
    {
      result =
        lumen::pipeline::ComputePathWithRetry(surface, parameters, 0.0, printer.GetProgress());
    }
    catch (const lumen::ParameterError&)
    {
      throw;
    }
    catch (const lumen::CancelledError&)
    {
      throw;
    }
    catch (const lumen::Error& e)
    {
      throw lumen::Error(options->Mesh + ": " + lumen::mesh::NonManifoldNote(check) + e.what());
    }
    printer.Finish();
    result.Warnings.insert(result.Warnings.begin(), check.Warnings.begin(), check.Warnings.end());
    lumen::Json report{ { "mesh", mesh.filename().string() }, { "parameters", parameters.ToJson() },
      { "centroids", result.Centroids->GetNumberOfPoints() },
      { "samples", result.Path->GetNumberOfPoints() }, { "planes_cut", result.PlanesCut },
      { "fit", result.Report }, { "warnings", result.Warnings }, { "method", result.Method },
      { "branch_tips", result.BranchTips }, { "paths", result.Paths } };
    if (parameters.Target)
    {
      report["target_wall_distance"] = result.TargetWallDistance;
      report["target_end_distance"] = result.TargetEndDistance;
      lumen::log::Info("path: the branch's wall comes " +
        std::to_string(result.TargetWallDistance) + " mm from the target; the path ends " +
        std::to_string(result.TargetEndDistance) + " mm from it");
    }
    lumen::OutputTransaction transaction(folder, inputs);
    lumen::io::WriteMesh(result.Path, transaction.Stage(out.filename().string()));
    lumen::io::WriteMesh(result.Centroids, transaction.Stage(stem + "-centroids.vtp"));
    lumen::WriteJsonFile(transaction.Stage(stem + "-path.json"), report);
    transaction.Commit();
    lumen::log::Info("path: " + result.Report);
  };
  return command;
}
