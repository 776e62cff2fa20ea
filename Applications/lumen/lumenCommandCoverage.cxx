// lumen coverage: how much of the lumen wall a fly-through along the walk-through shows, one way,
// back, both ways and after visiting the unseen patches in order (lumenCoverageStudy.h).
#include "lumenCli.h"
#include "lumenCoverageStudy.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenMeshIO.h"
#include "lumenMeshTopology.h"
#include "lumenOutput.h"

#include <vtkPolyData.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace
{
using lumen::rendering::CoverageParameters;
using lumen::rendering::VisitParameters;

struct CoverageOptions
{
  explicit CoverageOptions(CLI::App* app)
    : Coverage(app)
    , Visits(app)
  {
  }
  std::string Mesh;
  std::string Path;
  std::string Out;
  std::string Seen;
  lumen::cli::ParameterFlags<CoverageParameters> Coverage;
  lumen::cli::ParameterFlags<VisitParameters> Visits;
};

std::string Percent(double fraction)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * fraction << " %";
  return s.str();
}

/// Reads the mesh and the path, each error naming its file.
void ReadInputs(const CoverageOptions& options, vtkSmartPointer<vtkPolyData>& surface,
  vtkSmartPointer<vtkPolyData>& path)
{
  surface = lumen::io::ReadMesh(options.Mesh);
  if (surface->GetNumberOfPolys() == 0)
  {
    throw lumen::Error(options.Mesh + ": the mesh has no triangles");
  }
  lumen::mesh::CheckTopology(surface, options.Mesh);
  path = lumen::io::ReadMesh(options.Path);
  try
  {
    lumen::rendering::CheckPathInside(surface, path);
  }
  catch (const lumen::Error& e)
  {
    throw lumen::Error(options.Path + ": " + e.what() + " '" + options.Mesh + "'");
  }
}
} // namespace

lumen::cli::Command lumen::cli::AddCoverageCommand(CLI::App& parent)
{
  Command command;
  CLI::App* app = parent.add_subcommand("coverage",
    "Measure how much of the wall a fly-through along the path shows (one way, back, both "
    "ways, after visiting the unseen patches)");
  auto options = std::make_shared<CoverageOptions>(app);
  command.App = app;
  app->add_option("mesh", options->Mesh, "Lumen surface (.vtp, .vtk, .stl, .obj, .ply)")
    ->required();
  app->add_option("path", options->Path, "Walk-through path (.vtp as `lumen path` writes)")
    ->required();
  options->Coverage.Add("--fov", &CoverageParameters::FieldOfView, "fov",
    "Full angle of the circular field of view (degrees, 30-170)");
  options->Coverage.Add("--distance", &CoverageParameters::ViewingDistance, "distance",
    "Wall farther than this from the camera counts as not seen (mm, > 0)");
  options->Visits.Add("--min-patch", &VisitParameters::MinimumPatchArea, "minimum_patch_area",
    "Unseen patches smaller than this are not visited (mm²)");
  options->Visits.Add("--max-poses", &VisitParameters::MaximumPoses, "maximum_poses",
    "At most this many poses are added to visit the unseen patches");
  app->add_option("--out", options->Out, "Write the JSON report here as well (.json)");
  app->add_option("--seen", options->Seen,
    "Write the surface with the cell array 'Seen' (0/1, after the visits) here (.vtp)");
  SetExample(app, "lumen coverage run/surface.vtp run/path.vtp --out run/coverage.json");

  command.Run = [options]
  {
    CoverageParameters coverage;
    VisitParameters visits;
    options->Coverage.Apply(coverage);
    options->Visits.Apply(visits);
    coverage.Validate();
    visits.Validate();
    const std::vector<std::filesystem::path> inputs{ options->Mesh, options->Path };
    for (const std::string* file : { &options->Out, &options->Seen })
    {
      if (!file->empty())
      {
        lumen::CheckOutputNotInput(*file, inputs, file == &options->Out ? "--out" : "--seen");
      }
    }
    if (!options->Seen.empty() && std::filesystem::path(options->Seen).extension() != ".vtp")
    {
      throw lumen::ParameterError(
        "--seen: the surface is written as .vtp, got '" + options->Seen + "'");
    }
    vtkSmartPointer<vtkPolyData> surface;
    vtkSmartPointer<vtkPolyData> path;
    ReadInputs(*options, surface, path);
    ProgressPrinter printer("coverage");
    lumen::rendering::CoverageStudy study;
    try
    {
      study =
        lumen::rendering::RunCoverageStudy(surface, path, coverage, visits, printer.GetProgress());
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
      throw lumen::Error(options->Path + ": " + e.what());
    }
    printer.Finish();
    lumen::Json report{ { "mesh", std::filesystem::path(options->Mesh).filename().string() },
      { "path", std::filesystem::path(options->Path).filename().string() },
      { "parameters",
        { { "fov", coverage.FieldOfView }, { "distance", coverage.ViewingDistance },
          { "minimum_patch_area", visits.MinimumPatchArea },
          { "maximum_poses", visits.MaximumPoses }, { "method", "ray-cast" } } } };
    report.update(study.ToJson());
    // Each file is staged in its own folder and moved into place once everything was written.
    std::vector<std::unique_ptr<lumen::OutputTransaction>> transactions;
    const auto stage = [&](const std::string& file)
    {
      const std::filesystem::path out(file);
      transactions.push_back(std::make_unique<lumen::OutputTransaction>(
        out.has_parent_path() ? out.parent_path() : std::filesystem::path("."), inputs));
      return transactions.back()->Stage(out.filename().string());
    };
    if (!options->Out.empty())
    {
      lumen::WriteJsonFile(stage(options->Out), report);
    }
    if (!options->Seen.empty())
    {
      lumen::io::WriteMesh(study.SeenSurface, stage(options->Seen));
    }
    for (const auto& transaction : transactions)
    {
      transaction->Commit();
    }
    std::cout << report.dump(2) << std::endl;
    lumen::log::Info("coverage: one way " + Percent(study.OneWay.AreaFraction()) + ", back " +
      Percent(study.Back.AreaFraction()) + ", both ways " + Percent(study.BothWays.AreaFraction()) +
      ", after " + std::to_string(study.Visits.PatchesVisited) + " patches visited " +
      Percent(study.AfterVisits.AreaFraction()));
  };
  return command;
}
