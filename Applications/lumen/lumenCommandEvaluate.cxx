// lumen evaluate: measures a result against a reference and prints JSON. Mode implemented: a
// path against a reference centreline (--path, --truth-centerline, optional --mesh). Each mode
// is one function below; the segmentation mode (--mask/--truth) is added beside it.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenMeshIO.h"
#include "lumenMeshTopology.h"
#include "lumenPath.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <iostream>
#include <memory>

namespace
{
struct EvaluateOptions
{
  std::string Path;
  std::string TruthCenterline;
  std::string Mesh;
  double Tolerance = 4.0;
  std::string Mask;
  std::string Truth;
};

lumen::Json EvaluateMaskMode(const EvaluateOptions& options)
{
  if (options.Truth.empty())
  {
    throw lumen::ParameterError("--mask needs --truth (the reference mask on the same grid)");
  }
  auto mask = lumen::io::ReadVolume(options.Mask);
  auto truth = lumen::io::ReadVolume(options.Truth);
  lumen::Json j = lumen::segmentation::CompareMasks(mask, truth).ToJson();
  j["mode"] = "mask";
  return j;
}

lumen::Json EvaluatePathMode(const EvaluateOptions& options)
{
  if (options.TruthCenterline.empty())
  {
    throw lumen::ParameterError("--path needs --truth-centerline (the reference to compare with)");
  }
  if (!(options.Tolerance > 0.0))
  {
    throw lumen::ParameterError("--tolerance: must be > 0 mm");
  }
  vtkSmartPointer<vtkPolyData> path = lumen::io::ReadMesh(options.Path);
  vtkSmartPointer<vtkPolyData> truth = lumen::io::ReadMesh(options.TruthCenterline);
  vtkSmartPointer<vtkPolyData> mesh;
  if (!options.Mesh.empty())
  {
    mesh = lumen::io::ReadMesh(options.Mesh);
    lumen::mesh::CheckTopology(mesh, options.Mesh);
  }
  if (path->GetNumberOfLines() == 0)
  {
    throw lumen::Error(options.Path + ": no polyline in the path file");
  }
  if (truth->GetNumberOfLines() == 0)
  {
    throw lumen::Error(options.TruthCenterline + ": no polyline in the reference centreline");
  }
  if (mesh && mesh->GetNumberOfPolys() == 0)
  {
    throw lumen::Error(options.Mesh + ": the mesh has no triangles");
  }
  const auto e = lumen::path::EvaluatePath(path, truth, mesh, options.Tolerance);
  lumen::Json j = e.ToJson();
  j["mode"] = "path";
  return j;
}
} // namespace

lumen::cli::Command lumen::cli::AddEvaluateCommand(CLI::App& parent)
{
  auto options = std::make_shared<EvaluateOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand(
    "evaluate", "Measure a result against a reference and print JSON (path vs. centreline)");
  command.App = app;
  app->add_option("--path", options->Path, "Path polyline to evaluate (.vtp)");
  app->add_option("--truth-centerline", options->TruthCenterline,
    "Reference centreline (one or more polylines; the nearest is compared)");
  app->add_option("--mesh", options->Mesh,
    "Lumen surface: adds the fraction of samples inside and the minimum clearance");
  app->add_option("--tolerance", options->Tolerance,
    "A reference point counts as covered within this distance of the path (mm)");
  app->add_option(
    "--mask", options->Mask, "Segmentation mask to evaluate (volume, non-zero inside)");
  app->add_option("--truth", options->Truth, "Reference mask on the same grid");
  SetExample(app,
    "lumen evaluate --path path.vtp --truth-centerline phantom/truth-centerline.vtp --mesh "
    "surface.vtp");
  command.Run = [options]
  {
    if (!options->Mask.empty())
    {
      std::cout << EvaluateMaskMode(*options).dump(2) << std::endl;
      return;
    }
    if (options->Path.empty())
    {
      throw lumen::ParameterError("nothing to evaluate: give --path with --truth-centerline");
    }
    std::cout << EvaluatePathMode(*options).dump(2) << std::endl;
  };
  return command;
}
