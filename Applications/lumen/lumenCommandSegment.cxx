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
#include "lumenPipeline.h"
#include "lumenSegmentation.h"
#include "lumenSegmentationFlags.h"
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
  SegmentOptions(CLI::App* app)
    : Flags(app, "")
  {
  }
  std::string Input;
  std::vector<std::string> Seeds;
  bool Index = false;
  std::string SeedsFile;
  std::string Config;
  std::string Output;
  std::string LevelSet;
  lumen::cli::SegmentationFlags Flags;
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

void RunSegment(const SegmentOptions& o)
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

  SegmentationParameters p =
    lumen::pipeline::ReadStageParameters<SegmentationParameters>(o.Config, "segmentation");
  o.Flags.Apply(p);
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
  lumen::segmentation::CheckSegmentableSize(volume, input.string());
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
    << (result.Statistics.LeakFound      ? " (the front before a leak)"
           : result.Statistics.Converged ? " (converged)"
                                         : " (iteration limit)")
    << ", " << result.Statistics.SecondsTotal << " s; parameters in "
    << (folder / (stem + ".params.json")).string();
  std::cout << s.str() << std::endl;
}

} // namespace

lumen::cli::Command lumen::cli::AddSegmentCommand(CLI::App& parent)
{
  Command command;
  CLI::App* app = parent.add_subcommand("segment",
    "Segment an organ's lumen from seeds with a level-set active contour (ITK-SNAP's edge, "
    "threshold or cluster speed); writes the mask, its parameters and statistics");
  auto options = std::make_shared<SegmentOptions>(app);
  app->add_option("VOLUME", options->Input, "Input volume or DICOM folder")->required();
  RecordFlag(app, "seeds",
    app->add_option("--seed", options->Seeds,
      "Seed x,y,z[,r]: a bubble centre (mm, LPS) and radius (mm, default 3); repeatable; "
      "adds to --seeds, replaces the seeds of --config"));
  app->add_flag("--index", options->Index, "--seed values are voxel indices, not mm");
  app->add_option(
    "--seeds", options->SeedsFile, "A seeds.json (e.g. a phantom's) with a \"seeds\" list");
  app->add_option("--config", options->Config,
    "Parameters JSON (as written beside a mask, or a run.json: its 'segmentation' section)");
  app->add_option("--out", options->Output, "Output mask (uint8 volume)")->required();
  app->add_option("--levelset", options->LevelSet, "Also write the level set (float volume)");
  SetExample(app,
    "lumen segment phantom/volume.nrrd --seeds phantom/seeds.json --preset report --out mask.nrrd");
  command.App = app;
  command.Run = [options] { RunSegment(*options); };
  return command;
}
