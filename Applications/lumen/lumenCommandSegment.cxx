// lumen segment VOLUME --seed x,y,z[,r] ... --out mask.nrrd: the level-set segmentation from
// seeds, with every parameter from --config and/or flags (flags win); the effective parameters
// and the run's statistics are written beside the mask, so any run can be reproduced.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenGeometry.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <iostream>
#include <sstream>

namespace
{
namespace fs = std::filesystem;
using lumen::segmentation::SegmentationParameters;

struct SegmentOptions
{
  std::string Input;
  std::vector<std::string> Seeds;
  bool Index = false;
  std::string SeedsFile;
  std::string Config;
  std::string Preset;
  std::string Mode;
  double Propagation = 0.0;
  double Curvature = 0.0;
  double Advection = 0.0;
  int Iterations = 0;
  double Rms = 0.0;
  std::string Roi;
  bool NoRoiGrow = false;
  double RoiMargin = 0.0;
  double ResampleMm = 0.0;
  double Lower = 0.0;
  double Upper = 0.0;
  std::vector<std::string> Bands;
  double Smoothness = 0.0;
  double InterfaceWidth = 0.0;
  double RegionSigma = 0.0;
  int Clusters = 0;
  int Cluster = 0;
  std::string Output;
  std::string LevelSet;
};

/// "mask.nrrd" -> "mask", "mask.nii.gz" -> "mask".
std::string Stem(const fs::path& path)
{
  std::string name = path.filename().string();
  for (const char* ext : { ".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd", ".nii" })
  {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
    {
      return name.substr(0, name.size() - e.size());
    }
  }
  return path.stem().string();
}

void RunSegment(const SegmentOptions& o, CLI::App* app)
{
  const fs::path input = o.Input;
  const fs::path output = o.Output;
  if (!lumen::io::IsVolumePath(output) || fs::is_directory(output))
  {
    throw lumen::ParameterError("--out '" + o.Output +
      "': give a volume file name (.nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz)");
  }
  lumen::CheckOutputNotInput(output, { input }, "--out");
  if (!o.LevelSet.empty())
  {
    lumen::CheckOutputNotInput(o.LevelSet, { input }, "--levelset");
    if (lumen::SameFile(o.LevelSet, output))
    {
      throw lumen::ParameterError("--levelset: must differ from --out");
    }
  }

  SegmentationParameters p;
  if (!o.Config.empty())
  {
    p = SegmentationParameters::FromJson(lumen::ReadJsonFile(o.Config), o.Config);
  }
  if (!o.Preset.empty())
  {
    p.ApplyPreset(o.Preset, "--preset");
  }
  if (app->count("--mode"))
  {
    p.Mode = o.Mode;
  }
  if (app->count("--propagation"))
  {
    p.Propagation = o.Propagation;
  }
  if (app->count("--curvature"))
  {
    p.Curvature = o.Curvature;
  }
  if (app->count("--advection"))
  {
    p.Advection = o.Advection;
  }
  if (app->count("--iterations"))
  {
    p.Iterations = o.Iterations;
  }
  if (app->count("--rms"))
  {
    p.RmsThreshold = o.Rms;
  }
  if (app->count("--lower"))
  {
    p.ThresholdLower = o.Lower;
  }
  if (app->count("--upper"))
  {
    p.ThresholdUpper = o.Upper;
  }
  if (!o.Bands.empty())
  {
    p.ThresholdBands.clear();
    for (const std::string& text : o.Bands)
    {
      const std::vector<double> v = lumen::ParseNumberList(text, "--band");
      if (v.size() != 2 || !(v[0] < v[1]))
      {
        throw lumen::ParameterError(
          "--band '" + text + "': expected lower,upper with the lower below the upper");
      }
      p.ThresholdBands.push_back({ v[0], v[1] });
    }
  }
  if (app->count("--smoothness"))
  {
    p.ThresholdSmoothness = o.Smoothness;
  }
  if (app->count("--interface-width"))
  {
    p.ThresholdInterfaceWidth = o.InterfaceWidth;
  }
  if (app->count("--region-sigma"))
  {
    p.RegionSigma = o.RegionSigma;
  }
  if (app->count("--clusters"))
  {
    p.ClusterCount = o.Clusters;
  }
  if (app->count("--cluster"))
  {
    p.Cluster = o.Cluster;
  }
  if (app->count("--roi-margin"))
  {
    p.RoiMargin = o.RoiMargin;
  }
  if (app->count("--resample"))
  {
    p.ResampleMm = o.ResampleMm;
  }
  if (o.NoRoiGrow)
  {
    p.RoiGrow = false;
  }
  if (!o.Roi.empty())
  {
    const std::vector<double> v = lumen::ParseNumberList(o.Roi, "--roi");
    if (v.size() != 6)
    {
      throw lumen::ParameterError("--roi '" + o.Roi + "': expected i0,j0,k0,i1,j1,k1 (voxels)");
    }
    std::array<int, 6> roi{};
    for (int i = 0; i < 6; ++i)
    {
      roi[i] = static_cast<int>(std::lround(v[i]));
    }
    p.Roi = roi;
  }
  // Validate what can be checked before the (slow) read.
  if (!o.SeedsFile.empty())
  {
    p.Seeds = SegmentationParameters::SeedsFromJson(lumen::ReadJsonFile(o.SeedsFile), o.SeedsFile);
  }
  std::vector<std::pair<std::array<double, 3>, double>> given;
  for (const std::string& text : o.Seeds)
  {
    double radius = 3.0;
    const std::array<double, 3> point = lumen::ParsePoint(text, "--seed", &radius);
    if (!(radius > 0.0))
    {
      throw lumen::ParameterError("--seed '" + text + "': the radius must be > 0 mm");
    }
    given.emplace_back(point, radius);
  }
  // --seed replaces the seeds of --config but adds to those of --seeds (e.g. a phantom's seeds
  // and one more bubble in the gastric fluid).
  if (!given.empty() && o.SeedsFile.empty())
  {
    p.Seeds.clear();
  }
  if (given.empty() && p.Seeds.empty())
  {
    throw lumen::ParameterError(
      "--seed: give at least one seed (or --seeds FILE, or seeds in --config)");
  }
  {
    SegmentationParameters check = p;
    if (check.Seeds.empty())
    {
      check.Seeds.push_back({});
    }
    check.Validate();
  }

  lumen::cli::ProgressPrinter reading("reading " + input.filename().string());
  auto volume = lumen::io::ReadVolume(input, {}, reading.GetProgress());
  reading.Finish();
  const lumen::ImageGeometry g = lumen::io::GetGeometry(volume);
  for (const auto& [point, radius] : given)
  {
    lumen::segmentation::Seed seed;
    seed.Radius = radius;
    if (o.Index)
    {
      const Eigen::Vector3d x = g.IndexToPhysical(Eigen::Vector3d(point[0], point[1], point[2]));
      seed.Point = { x[0], x[1], x[2] };
    }
    else
    {
      seed.Point = point;
    }
    p.Seeds.push_back(seed);
  }

  lumen::cli::ProgressPrinter printer("segmenting");
  const auto result = lumen::segmentation::Segment(volume, p, printer.GetProgress());
  printer.Finish();

  const std::string stem = Stem(output);
  const fs::path folder = output.has_parent_path() ? output.parent_path() : fs::path(".");
  lumen::OutputTransaction transaction(folder, { input });
  lumen::io::WriteVolume(result.Mask, transaction.Stage(output.filename().string()));
  lumen::WriteJsonFile(transaction.Stage(stem + ".params.json"), p.ToJson());
  lumen::Json stats = result.Statistics.ToJson();
  stats["input"] = input.string();
  lumen::WriteJsonFile(transaction.Stage(stem + ".stats.json"), stats);
  const fs::path levelSet = o.LevelSet;
  const bool levelSetHere = !o.LevelSet.empty() &&
    lumen::SameFile(levelSet.has_parent_path() ? levelSet.parent_path() : fs::path("."), folder);
  if (levelSetHere)
  {
    lumen::io::WriteVolume(result.LevelSet, transaction.Stage(levelSet.filename().string()));
  }
  transaction.Commit();
  if (!o.LevelSet.empty() && !levelSetHere)
  {
    lumen::io::WriteVolume(result.LevelSet, levelSet);
  }
  std::ostringstream s;
  s << "wrote " << output.string() << ": " << result.Statistics.VolumeMl << " mL, "
    << result.Statistics.Iterations << " iterations"
    << (result.Statistics.Converged ? " (converged)" : " (iteration limit)") << ", "
    << result.Statistics.SecondsTotal << " s; parameters in "
    << (folder / (stem + ".params.json")).string();
  std::cout << s.str() << std::endl;
}

} // namespace

lumen::cli::Command lumen::cli::AddSegmentCommand(CLI::App& parent)
{
  auto options = std::make_shared<SegmentOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("segment",
    "Segment an organ's lumen from seeds with a level-set active contour (ITK-SNAP's edge, "
    "threshold or cluster speed); writes the mask, its parameters and statistics");
  app->add_option("VOLUME", options->Input, "Input volume or DICOM folder")->required();
  app->add_option("--seed", options->Seeds,
    "Seed x,y,z[,r]: a bubble centre (mm, LPS) and radius (mm, default 3); repeatable; "
    "adds to --seeds, replaces the seeds of --config");
  app->add_flag("--index", options->Index, "--seed values are voxel indices, not mm");
  app->add_option(
    "--seeds", options->SeedsFile, "A seeds.json (e.g. a phantom's) with a \"seeds\" list");
  app->add_option("--config", options->Config, "Parameters JSON (as written beside a mask)");
  app->add_option("--preset", options->Preset,
    "report (1, 0.2, 5), itksnap-edge (1, 0.2, 2) or itksnap-region (1, 0.2, 0)");
  app->add_option("--mode", options->Mode, "Speed image: edge, threshold or cluster");
  app->add_option("--propagation", options->Propagation, "Balloon weight");
  app->add_option("--curvature", options->Curvature, "Curvature weight");
  app->add_option("--advection", options->Advection, "Advection weight (edge mode)");
  app->add_option("--iterations", options->Iterations, "Iteration limit (>= 1)");
  app->add_option("--rms", options->Rms, "RMS-change convergence threshold");
  app->add_option("--lower", options->Lower, "Threshold mode: lower intensity bound");
  app->add_option("--upper", options->Upper, "Threshold mode: upper intensity bound");
  app->add_option("--band", options->Bands,
    "Threshold mode: one more band lower,upper that counts as inside (e.g. fluid besides gas); "
    "repeatable");
  app->add_option(
    "--smoothness", options->Smoothness, "Threshold mode: width of the ramp at each bound");
  app->add_option("--interface-width", options->InterfaceWidth,
    "Threshold mode: runs of voxels between two bands at most this long (mm, 0: off; default 5) "
    "with one band on each side (a gas-fluid level) count as inside");
  app->add_option("--region-sigma", options->RegionSigma,
    "Threshold/cluster mode: Gaussian pre-smoothing (mm, 0: none)");
  app->add_option("--clusters", options->Clusters, "Cluster mode: number of classes (2..10)");
  app->add_option(
    "--cluster", options->Cluster, "Cluster mode: class index by brightness (-1: the seeds')");
  app->add_option("--roi", options->Roi, "Working box i0,j0,k0,i1,j1,k1 (voxels, inclusive)");
  app->add_option("--roi-margin", options->RoiMargin,
    "Margin (mm) of the automatic working box around the seeds' bubbles (default 30)");
  app->add_flag("--no-roi-grow", options->NoRoiGrow, "Keep the working box fixed");
  app->add_option("--resample", options->ResampleMm,
    "Segment on an isotropic grid of this spacing (mm, 0.1..20) and bring the result back onto "
    "the input's grid (default 0: the input's own grid)");
  app->add_option("--out", options->Output, "Output mask (uint8 volume)")->required();
  app->add_option("--levelset", options->LevelSet, "Also write the level set (float volume)");
  SetExample(app,
    "lumen segment phantom/volume.nrrd --seeds phantom/seeds.json --preset report --out mask.nrrd");
  command.App = app;
  command.Run = [options, app] { RunSegment(*options, app); };
  return command;
}
