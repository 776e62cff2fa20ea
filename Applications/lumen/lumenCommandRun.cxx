// `lumen run`: the main job, from a source volume (the built-in phantom or a user's volume)
// through every stage — segmentation, surface, lapped texture, walk-through path — into one
// output folder, through the pipeline library (lumenPipeline.h) that the viewer calls too. Each
// stage's results are written atomically as soon as they exist, so a later failure leaves the
// earlier results whole. The effective parameters of every stage are saved in run.json, and
// `lumen run --config DIR/run.json` reproduces the run. On the phantom, the results are also
// compared with its exact ground truth (evaluation.json). Ctrl-C or SIGTERM stops the run at the
// next cancel point with the completed stages' files whole (lumenInterrupt.h).
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenInterrupt.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenPipeline.h"
#include "lumenRenderWindow.h"
#include "lumenRunViews.h"
#include "lumenSegmentationFlags.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace fs = std::filesystem;

namespace lumen
{
namespace cli
{
namespace
{

using pipeline::RunParameters;
using pipeline::Stage;

/// The flags that are not a member of a stage's parameters, or need parsing.
struct RunOptions
{
  std::string Source;
  std::string Out = "lumen-out";
  std::string Config;
  std::string Spacing;
  std::string StackSpacing;
  std::string Series;
  std::vector<std::string> Seeds;
  bool Index = false;
  std::string Start;
  std::string End;
  std::string Target;
  bool NoTexture = false;
};

struct RunFlags
{
  RunFlags(CLI::App* app)
    : Phantom(app, "phantom")
    , Segmentation(app, "segmentation")
    , Path(app, "path")
  {
  }
  RunOptions Options;
  ParameterFlags<phantom::PhantomParameters> Phantom;
  SegmentationFlags Segmentation;
  ParameterFlags<path::PathParameters> Path;
};

/// The run's outputs, printed at the end as a table of file -> what it is.
class Summary
{
public:
  void Add(const std::vector<std::pair<std::string, std::string>>& lines)
  {
    this->Files.insert(this->Files.end(), lines.begin(), lines.end());
  }
  void Note(const std::string& line) { this->Notes.push_back(line); }
  void Print(const fs::path& folder) const
  {
    std::cout << "Results in " << folder.string() << "/" << std::endl;
    for (const auto& [name, what] : this->Files)
    {
      std::cout << "  " << std::left << std::setw(26) << name << what << std::endl;
    }
    for (const std::string& line : this->Notes)
    {
      std::cout << line << std::endl;
    }
  }

private:
  std::vector<std::pair<std::string, std::string>> Files;
  std::vector<std::string> Notes;
};

std::string Fixed(double value, int digits)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

RunParameters EffectiveParameters(const RunFlags& flags)
{
  const RunOptions& options = flags.Options;
  RunParameters parameters;
  if (!options.Config.empty())
  {
    parameters = RunParameters::FromJson(ReadJsonFile(options.Config), options.Config);
  }
  // Flags override the configuration file.
  if (!options.Source.empty())
  {
    parameters.Source = options.Source;
  }
  flags.Phantom.Apply(parameters.Phantom);
  if (!options.Spacing.empty())
  {
    parameters.Phantom.Spacing = ParseTriple(options.Spacing, "--spacing");
  }
  if (!options.StackSpacing.empty())
  {
    parameters.StackSpacing = ParseTriple(options.StackSpacing, "--stack-spacing");
  }
  if (!options.Series.empty())
  {
    parameters.SeriesUid = options.Series;
  }
  // The organ's path parameters; its segmentation parameters come with the flags below.
  if (!flags.Segmentation.Organ().empty())
  {
    pipeline::ApplyOrgan(parameters, flags.Segmentation.Organ(), "--organ");
    // On the phantom, the organ's own phantom (the airway's bronchial tree, the colon).
    if (parameters.IsPhantom())
    {
      parameters.Phantom.Organ = pipeline::PhantomOrgan(flags.Segmentation.Organ());
    }
  }
  flags.Segmentation.Apply(parameters.Segmentation);
  if (flags.Segmentation.ModeChosen())
  {
    parameters.SegmentationModeChosen = true;
  }
  if (!options.Start.empty())
  {
    parameters.Path.Start = ParseTriple(options.Start, "--start");
  }
  if (!options.End.empty())
  {
    parameters.Path.End = ParseTriple(options.End, "--end");
  }
  if (!options.Target.empty())
  {
    parameters.Path.Target = ParseTriple(options.Target, "--target");
  }
  flags.Path.Apply(parameters.Path);
  if (options.NoTexture)
  {
    parameters.Texture.Enabled = false;
  }
  parameters.Validate();
  return parameters;
}

/// Seeds typed on the command line (mm, or voxel indices with --index) in the volume's frame.
std::vector<segmentation::Seed> SeedsFromOptions(const RunOptions& options, vtkImageData* volume)
{
  std::vector<segmentation::Seed> seeds;
  const ImageGeometry geometry = io::GetGeometry(volume);
  for (const std::string& text : options.Seeds)
  {
    segmentation::Seed seed;
    double radius = seed.Radius;
    const auto value = ParsePoint(text, "--seed", &radius);
    const Eigen::Vector3d p = geometry.UserPointToPhysical(value, options.Index);
    seed.Point = { p.x(), p.y(), p.z() };
    seed.Radius = radius;
    seeds.push_back(seed);
  }
  return seeds;
}

/// The phantom's evaluation as the summary's closing lines.
void NoteEvaluation(const Json& evaluation, Summary& summary)
{
  const Json& masks = evaluation["segmentation"];
  const Json& path = evaluation["path"];
  summary.Note("Segmentation vs truth: Dice " + Fixed(masks["dice"].get<double>(), 3) +
    ", mean surface distance " +
    (masks["mean_surface_distance_mm"].is_number()
        ? Fixed(masks["mean_surface_distance_mm"].get<double>(), 2)
        : std::string("n/a")) +
    " mm");
  summary.Note("Path vs truth centreline: mean " + Fixed(path["mean_distance"].get<double>(), 2) +
    " mm, max " + Fixed(path["max_distance"].get<double>(), 2) + " mm, " +
    Fixed(100.0 * path["coverage"].get<double>(), 1) + " % of its length covered, " +
    Fixed(100.0 * path["inside_fraction"].get<double>(), 1) + " % of samples inside the lumen");
}

/// The run's pictures; without an X display one line says so and the run still succeeds.
void WriteViews(const pipeline::RunResult& result, const fs::path& out, Summary& summary)
{
  std::string noDisplay;
  if (!rendering::HasDisplay(&noDisplay))
  {
    log::Warning("no view pictures: " + noDisplay);
    return;
  }
  ProgressPrinter printer("views");
  summary.Add(rendering::WriteRunViews(result, out));
  printer.Finish();
}

/// The end of an interrupted run's message.
std::string KeptIn(const fs::path& out)
{
  return "; the files of the completed stages are in " + out.string() + "/";
}

/// The run itself. Every Progress carries `cancel` (set by a signal); `running` names the step
/// under way, for the message of an interrupted run.
void RunInto(
  const RunFlags& flags, const std::shared_ptr<std::atomic<bool>>& cancel, std::string& running)
{
  const RunOptions& options = flags.Options;
  RunParameters parameters = EffectiveParameters(flags);
  for (const std::string& text : options.Seeds)
  {
    double radius = 0.0;
    ParsePoint(text, "--seed", &radius); // a typo must not cost a whole phantom or DICOM load
  }

  const fs::path out = options.Out;
  std::vector<fs::path> inputs;
  if (!options.Config.empty())
  {
    inputs.push_back(options.Config);
  }
  if (!parameters.IsPhantom())
  {
    inputs.push_back(parameters.Source);
  }
  for (const std::string& name : pipeline::RunOutputNames())
  {
    CheckOutputNotInput(out / name, inputs);
  }
  for (const char* name : { "coverage.json", "view-unfolded.png", "view-model.png",
         "view-external.png", "view-internal.png" })
  {
    CheckOutputNotInput(out / name, inputs);
  }

  Summary summary;
  pipeline::RunResult result;
  {
    running = parameters.IsPhantom() ? "phantom" : "read";
    ProgressPrinter printer(running, cancel);
    result = pipeline::LoadSource(parameters, printer.GetProgress());
    printer.Finish();
  }
  InterruptGuard::Check("while reading the source; nothing was written");
  if (!options.Seeds.empty())
  {
    parameters.Segmentation.Seeds = SeedsFromOptions(options, result.Volume);
  }
  parameters.CheckSeeds();
  summary.Add(pipeline::WriteStageOutputs(Stage::Source, parameters, result, out, inputs));
  // Saved before the stages run, so a failed run can be inspected and re-run as it was.
  pipeline::WriteRunParameters(parameters, out);

  std::unique_ptr<ProgressPrinter> printer;
  pipeline::RunCallbacks callbacks;
  callbacks.Begin = [&](Stage stage)
  {
    running = pipeline::StageName(stage);
    printer = std::make_unique<ProgressPrinter>(running, cancel);
    return printer->GetProgress();
  };
  callbacks.End = [&](Stage stage, const RunParameters& p, const pipeline::RunResult& r)
  {
    printer->Finish();
    summary.Add(pipeline::WriteStageOutputs(stage, p, r, out, inputs));
    // A signal during the writing: the stage's files are whole, stop before the next one.
    InterruptGuard::Check("after the " + running + " stage" + KeptIn(out));
  };
  pipeline::RunStages(parameters, result, callbacks);
  if (!result.Evaluation.is_null())
  {
    NoteEvaluation(result.Evaluation, summary);
  }
  pipeline::WriteRunParameters(parameters, out);
  summary.Add({ { "run.json", "this run's parameters (lumen run --config run.json)" } });
  {
    running = "coverage";
    ProgressPrinter printer(running, cancel);
    summary.Add(rendering::WriteRunCoverage(result, out, printer.GetProgress()));
    printer.Finish();
  }
  running = "views";
  WriteViews(result, out, summary);
  summary.Print(out);
}

void Run(const RunFlags& flags)
{
  const InterruptGuard interrupt;
  std::string running = "setup";
  try
  {
    RunInto(flags, interrupt.GetCancelFlag(), running);
  }
  catch (const CancelledError&)
  {
    if (InterruptGuard::Received() == 0)
    {
      throw;
    }
    // The stage under way wrote nothing: its staging folder went as the stack unwound.
    throw InterruptGuard::Make("in the " + running + " stage" + KeptIn(flags.Options.Out));
  }
}

} // namespace

Command AddRunCommand(CLI::App& parent)
{
  Command command;
  CLI::App* app = parent.add_subcommand(
    "run", "Run the whole pipeline (segment, surface, texture, path) on the phantom or a volume");
  auto flags = std::make_shared<RunFlags>(app);
  RunOptions& options = flags->Options;
  app->add_option("source", options.Source,
    "'phantom' (the built-in phantom, the default) or a volume: NRRD, MetaImage, NIfTI, a DICOM "
    "folder or a folder of 2D slices");
  app->add_option("-o,--out", options.Out, "Output folder (created if missing)")
    ->capture_default_str();
  app->add_option("--config", options.Config, "JSON file of the run's parameters (as run.json)");
  using phantom::PhantomParameters;
  flags->Phantom.Add(
    "--size", &PhantomParameters::Size, "size", "Phantom size: small, medium or large");
  flags->Phantom.Add(
    "--modality", &PhantomParameters::Modality, "modality", "Phantom modality: ct or rgb");
  flags->Phantom.Add("--noise-seed", &PhantomParameters::Seed, "seed", "Phantom noise seed");
  flags->Phantom.Add("--noise", &PhantomParameters::NoiseHU, "noise", "Phantom noise sigma (HU)");
  RecordFlag(app, "phantom.spacing",
    app->add_option("--spacing", options.Spacing, "Phantom voxel spacing sx,sy,sz (mm)"));
  flags->Phantom.AddSwitch("--fluid-level", &PhantomParameters::FluidLevel, true, "fluid_level",
    "Phantom: gastric fluid below a level");
  flags->Phantom.AddSwitch("--collapsed", &PhantomParameters::Collapsed, true, "collapsed",
    "Colon phantom: a stretch of the sigmoid and of the descending colon collapsed to a 3 mm gas "
    "channel");
  RecordFlag(app, "stack_spacing",
    app->add_option(
      "--stack-spacing", options.StackSpacing, "Spacing sx,sy,sz (mm) of a folder of 2D slices"));
  RecordFlag(app, "series",
    app->add_option("--series", options.Series, "SeriesInstanceUID in a folder of several series"));
  RecordFlag(app, "segmentation.seeds",
    app->add_option("--seed", options.Seeds,
      "Segmentation seed x,y,z[,r] inside the organ (mm; voxel index with --index); "
      "repeatable. The phantom's own seeds are used when none is given"));
  app->add_flag("--index", options.Index, "--seed values are voxel indices, not mm");
  app->add_flag("--no-texture", options.NoTexture,
    "Skip the lapped texture stage (surface-textured.vtp, surface-texture.png)");
  RecordFlag(app, "path.start",
    app->add_option("--start", options.Start, "Path start x,y,z (mm, inside the lumen)"));
  RecordFlag(app, "path.end",
    app->add_option("--end", options.End, "Path end x,y,z (mm, inside the lumen)"));
  RecordFlag(app, "path.target",
    app->add_option("--target", options.Target,
      "Path to the branch whose wall comes nearest x,y,z (mm, outside the lumen: a nodule)"));
  flags->Path.AddSwitch("--all-branches", &path::PathParameters::AllBranches, true, "all_branches",
    "Branching lumen: one path per branch tip (a BranchId cell array)");
  flags->Path.AddSwitch("--strict", &path::PathParameters::Strict, true, "strict",
    "A path inside the lumen that misses the clearance is an error, not a warning");
  SetExample(app, "lumen run phantom --out lumen-out --size medium");
  command.App = app;
  command.Run = [flags] { Run(*flags); };
  return command;
}

} // namespace cli
} // namespace lumen
