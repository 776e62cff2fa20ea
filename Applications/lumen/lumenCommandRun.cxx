// `lumen run`: the main job, from a source volume (the built-in phantom or a user's volume)
// through every stage — segmentation, surface, lapped texture, walk-through path — into one
// output folder. Each
// stage's results are written atomically as soon as they exist, so a later failure leaves the
// earlier results whole. The effective parameters of every stage are saved in run.json, and
// `lumen run --config DIR/run.json` reproduces the run. On the phantom, the results are also
// compared with its exact ground truth (evaluation.json).
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenMeshIO.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenPath.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenSurface.h"
#include "lumenTextureIO.h"
#include "lumenTextureStage.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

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
  segmentation::SegmentationParameters Segmentation; ///< seeds: from the phantom when empty
  surface::SurfaceParameters Surface;
  path::PathParameters Path;
  TextureStageParameters Texture;

  RunParameters() { this->Surface.Input = "levelset"; }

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
    j["segmentation"] = this->Segmentation.ToJson();
    j["surface"] = this->Surface.ToJson();
    j["texture"] = this->Texture.ToJson();
    j["path"] = this->Path.ToJson();
    return j;
  }

  static RunParameters FromJson(const Json& j, const std::string& context)
  {
    CheckKnownKeys(j,
      { "source", "phantom", "stack_spacing", "series", "segmentation", "surface", "texture",
        "path" },
      context);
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
    if (j.contains("segmentation"))
    {
      p.Segmentation = segmentation::SegmentationParameters::FromJson(
        j["segmentation"], context + ": segmentation");
    }
    if (j.contains("surface"))
    {
      p.Surface = surface::SurfaceParameters::FromJson(j["surface"], context + ": surface");
    }
    if (j.contains("texture"))
    {
      p.Texture = TextureStageParameters::FromJson(j["texture"], context + ": texture");
    }
    if (j.contains("path"))
    {
      p.Path = path::PathParameters::FromJson(j["path"], context + ": path");
    }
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
  std::vector<std::string> Seeds;
  bool Index = false;
  std::string Preset;
  std::string Mode;
  std::string Start;
  std::string End;
  bool NoTexture = false;
};

/// The run's outputs, printed at the end as a table of file -> what it is.
class Summary
{
public:
  void Add(const std::string& file, const std::string& what)
  {
    this->Files.push_back({ file, what });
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

RunParameters EffectiveParameters(const RunOptions& options)
{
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
  if (!options.Preset.empty())
  {
    parameters.Segmentation.ApplyPreset(options.Preset, "--preset");
  }
  if (!options.Mode.empty())
  {
    parameters.Segmentation.Mode = options.Mode;
  }
  if (!options.Start.empty())
  {
    parameters.Path.Start = ParseTriple(options.Start, "--start");
  }
  if (!options.End.empty())
  {
    parameters.Path.End = ParseTriple(options.End, "--end");
  }
  if (options.NoTexture)
  {
    parameters.Texture.Enabled = false;
  }
  if (parameters.Source == "phantom")
  {
    parameters.Phantom.Validate();
  }
  parameters.Surface.Validate();
  parameters.Texture.Validate();
  parameters.Path.Validate();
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

std::array<double, 3> SeedsPoint(const Json& seeds, const char* key)
{
  return seeds.at(key).at("point").get<std::array<double, 3>>();
}

void Run(const RunOptions& options)
{
  RunParameters parameters = EffectiveParameters(options);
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
  const bool isPhantom = parameters.Source == "phantom";
  if (!isPhantom)
  {
    inputs.push_back(parameters.Source);
  }
  for (const char* name :
    { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp", "seeds.json", "phantom.json",
      "mask.nrrd", "levelset.nrrd", "surface.vtp", "surface-model.vtp", "surface-textured.vtp",
      "surface-texture.png", "centroids.vtp", "path.vtp", "evaluation.json", "run.json" })
  {
    CheckOutputNotInput(out / name, inputs);
  }

  Summary summary;
  vtkSmartPointer<vtkImageData> volume;
  phantom::Phantom truth;
  if (isPhantom)
  {
    {
      ProgressPrinter printer("phantom");
      truth = phantom::Generate(parameters.Phantom, printer.GetProgress());
      printer.Finish();
    }
    phantom::WritePhantom(truth, out);
    volume = truth.Volume;
    if (parameters.Segmentation.Seeds.empty())
    {
      parameters.Segmentation.Seeds =
        segmentation::SegmentationParameters::SeedsFromJson(truth.Seeds, "phantom seeds");
    }
    if (!parameters.Path.Start && !parameters.Path.End)
    {
      parameters.Path.Start = SeedsPoint(truth.Seeds, "start");
      parameters.Path.End = SeedsPoint(truth.Seeds, "end");
    }
    if (parameters.Phantom.FluidLevel && parameters.Phantom.Modality == "ct" &&
      options.Mode.empty() && parameters.Segmentation.Mode == "edge")
    {
      // Gas and gastric fluid are both lumen, the fat between them (-100 HU) is not: two
      // intensity bands, and the phantom's extra bubble in the fluid (seeds.json).
      auto& s = parameters.Segmentation;
      s.ApplyGasAndFluidBands();
      for (segmentation::Seed& seed : s.Seeds)
      {
        seed.Radius = std::min(seed.Radius, 10.0);
      }
    }
    if (parameters.Phantom.Modality == "rgb" && options.Mode.empty() &&
      parameters.Segmentation.Mode == "edge")
    {
      // Edge speed needs one intensity; a colour volume is segmented by its colour clusters.
      parameters.Segmentation.Mode = "cluster";
      parameters.Segmentation.ApplyPreset("itksnap-region");
    }
    summary.Add("volume.nrrd",
      "phantom " + parameters.Phantom.Modality + " volume (" + parameters.Phantom.Size + ")");
    summary.Add("truth-mask.nrrd", "ground-truth lumen mask");
    summary.Add("truth-centerline.vtp", "ground-truth centreline (mm)");
    summary.Add("seeds.json", "suggested seeds and the path's two ends");
    summary.Add("phantom.json", "phantom parameters");
  }
  else
  {
    io::VolumeReadOptions readOptions;
    readOptions.StackSpacing = parameters.StackSpacing;
    readOptions.SeriesUid = parameters.SeriesUid;
    {
      ProgressPrinter printer("read");
      volume = io::ReadVolume(parameters.Source, readOptions, printer.GetProgress());
      printer.Finish();
    }
    if (!options.Seeds.empty())
    {
      parameters.Segmentation.Seeds = SeedsFromOptions(options, volume);
    }
    if (parameters.Segmentation.Seeds.empty())
    {
      throw ParameterError("--seed: segmenting '" + parameters.Source +
        "' needs at least one seed inside the organ (x,y,z[,r] in mm, or voxel indices with "
        "--index)");
    }
    OutputTransaction transaction(out, inputs);
    io::WriteVolume(volume, transaction.Stage("volume.nrrd"));
    transaction.Commit();
    summary.Add("volume.nrrd", "the source volume in the run's working format");
  }
  parameters.Segmentation.Validate();
  // Saved before the stages run, so a failed run can be inspected and re-run as it was.
  WriteJsonFile(out / "run.json", parameters.ToJson());

  // Segmentation: seeds -> mask and level set.
  segmentation::SegmentationResult segmented;
  {
    ProgressPrinter printer("segment");
    segmented = segmentation::Segment(volume, parameters.Segmentation, printer.GetProgress());
    printer.Finish();
  }
  {
    OutputTransaction transaction(out, inputs);
    io::WriteVolume(segmented.Mask, transaction.Stage("mask.nrrd"));
    io::WriteVolume(segmented.LevelSet, transaction.Stage("levelset.nrrd"));
    transaction.Commit();
  }
  const auto& stats = segmented.Statistics;
  summary.Add("mask.nrrd",
    "lumen mask, " + Fixed(stats.VolumeMl, 1) + " mL, " + std::to_string(stats.Iterations) +
      " iterations");
  summary.Add("levelset.nrrd", "level set (negative inside)");

  // Surface: the level set's zero crossing, the component at the first seed.
  if (!parameters.Surface.Seed)
  {
    parameters.Surface.Seed = parameters.Segmentation.Seeds.front().Point;
  }
  surface::SurfaceResult surfaceResult;
  {
    ProgressPrinter printer("surface");
    surfaceResult =
      surface::ExtractSurface(segmented.LevelSet, parameters.Surface, printer.GetProgress());
    printer.Finish();
  }
  {
    OutputTransaction transaction(out, inputs);
    io::WriteMesh(surfaceResult.Mesh, transaction.Stage("surface.vtp"));
    if (surfaceResult.Decimated)
    {
      io::WriteMesh(surfaceResult.Decimated, transaction.Stage("surface-model.vtp"));
    }
    transaction.Commit();
  }
  const auto& quality = surfaceResult.Quality;
  summary.Add("surface.vtp",
    std::to_string(quality.Triangles) + " triangles, " + (quality.Closed ? "closed" : "open") +
      (quality.Manifold ? ", manifold" : ", non-manifold") + ", genus " +
      std::to_string(quality.Genus));
  if (surfaceResult.Decimated)
  {
    summary.Add("surface-model.vtp",
      "decimated copy for the model view (" +
        std::to_string(surfaceResult.Decimated->GetNumberOfPolys()) + " triangles)");
  }

  // Lapped texture over the full surface, with the mucosa texture beside it.
  std::optional<TextureStageResult> textured;
  if (parameters.Texture.Enabled)
  {
    vtkSmartPointer<vtkImageData> image = DefaultTexture(parameters.Texture);
    int dims[3];
    image->GetDimensions(dims);
    {
      ProgressPrinter printer("texture");
      textured = ApplyLappedTexture(surfaceResult.Mesh, dims[0], dims[1], nullptr,
        parameters.Texture, printer.GetProgress(), "the surface");
      printer.Finish();
    }
    OutputTransaction transaction(out, inputs);
    io::WriteMesh(textured->Mesh, transaction.Stage("surface-textured.vtp"));
    io::WriteTexture(image, transaction.Stage("surface-texture.png"));
    transaction.Commit();
    summary.Add("surface-textured.vtp",
      "lapped texture coordinates: " + std::to_string(textured->Patches) + " patches, " +
        Fixed(100.0 * textured->Coverage, 1) + " % of triangles covered, " +
        std::to_string(textured->Flipped) + " flipped");
    summary.Add("surface-texture.png", "the mucosa texture the coordinates map into");
  }

  // Walk-through path: slice centroids -> least-squares B-spline that stays inside.
  // The march is sensitive to planes much closer than the mesh's own resolution (a staircase
  // of voxel-sized facets swings the running direction), so the run tries the configured
  // spacing, then coarser ones, and keeps the first path that passes the clearance check.
  path::PathResult pathResult;
  {
    ProgressPrinter printer("path");
    const double configured = parameters.Path.PlaneSpacing;
    const double resolution = 2.0 * quality.MeanEdgeLength;
    std::vector<double> spacings{ configured };
    for (double factor : { 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0 })
    {
      const double candidate = std::max(configured, resolution) * factor;
      if (candidate > spacings.back() * 1.05)
      {
        spacings.push_back(candidate);
      }
    }
    std::string failures;
    for (size_t attempt = 0; attempt < spacings.size(); ++attempt)
    {
      path::PathParameters tried = parameters.Path;
      tried.PlaneSpacing = spacings[attempt];
      try
      {
        const double begin = static_cast<double>(attempt) / spacings.size();
        pathResult = path::ComputePath(surfaceResult.Mesh, tried,
          printer.GetProgress().Sub(begin, begin + 1.0 / spacings.size()));
        parameters.Path = tried;
        break;
      }
      catch (const CancelledError&)
      {
        throw;
      }
      catch (const Error& e)
      {
        failures +=
          (failures.empty() ? "" : "; ") + Fixed(tried.PlaneSpacing, 2) + " mm: " + e.what();
        if (attempt + 1 == spacings.size())
        {
          throw Error(
            "path: no plane spacing gave a path that stays inside the lumen (" + failures + ")");
        }
        log::Debug(
          "path: plane spacing " + Fixed(tried.PlaneSpacing, 2) + " mm failed: " + e.what());
      }
    }
    printer.Finish();
    if (parameters.Path.PlaneSpacing != configured)
    {
      log::Info("path: planes every " + Fixed(parameters.Path.PlaneSpacing, 2) + " mm (at " +
        Fixed(configured, 2) + " mm the path did not stay inside the lumen)");
    }
  }
  {
    OutputTransaction transaction(out, inputs);
    io::WriteMesh(pathResult.Centroids, transaction.Stage("centroids.vtp"));
    io::WriteMesh(pathResult.Path, transaction.Stage("path.vtp"));
    transaction.Commit();
  }
  summary.Add("centroids.vtp",
    std::to_string(pathResult.Centroids->GetNumberOfPoints()) + " cross-section centroids");
  summary.Add("path.vtp",
    "walk-through path, " + std::to_string(pathResult.Path->GetNumberOfPoints()) +
      " samples with frames");

  // The phantom has exact ground truth: say how close the run came.
  if (isPhantom)
  {
    const auto masks = segmentation::CompareMasks(segmented.Mask, truth.Mask);
    const auto pathError =
      path::EvaluatePath(pathResult.Path, truth.Centerline, surfaceResult.Mesh);
    Json evaluation;
    evaluation["segmentation"] = masks.ToJson();
    evaluation["path"] = pathError.ToJson();
    if (textured)
    {
      evaluation["texture"] = { { "triangles", textured->Triangles },
        { "patches", textured->Patches }, { "coverage", textured->Coverage },
        { "flipped_triangles", textured->Flipped }, { "area_distortion_mean", textured->AreaMean },
        { "area_distortion_p95", textured->AreaP95 },
        { "angle_distortion_mean", textured->AngleMean },
        { "angle_distortion_p95", textured->AngleP95 } };
    }
    WriteJsonFile(out / "evaluation.json", evaluation);
    summary.Add("evaluation.json", "comparison with the phantom's ground truth");
    summary.Note("Segmentation vs truth: Dice " + Fixed(masks.Dice, 3) +
      ", mean surface distance " + Fixed(masks.MeanSurfaceDistanceMm, 2) + " mm");
    summary.Note("Path vs truth centreline: mean " + Fixed(pathError.MeanDistance, 2) +
      " mm, max " + Fixed(pathError.MaxDistance, 2) + " mm, " +
      Fixed(100.0 * pathError.Coverage, 1) + " % of its length covered, " +
      Fixed(100.0 * pathError.InsideFraction, 1) + " % of samples inside the lumen");
  }

  WriteJsonFile(out / "run.json", parameters.ToJson());
  summary.Add("run.json", "this run's parameters (lumen run --config run.json)");
  summary.Print(out);
}

} // namespace

Command AddRunCommand(CLI::App& parent)
{
  auto options = std::make_shared<RunOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand(
    "run", "Run the whole pipeline (segment, surface, texture, path) on the phantom or a volume");
  app->add_option("source", options->Source,
    "'phantom' (the built-in phantom, the default) or a volume: NRRD, MetaImage, NIfTI, a DICOM "
    "folder or a folder of 2D slices");
  app->add_option("-o,--out", options->Out, "Output folder (created if missing)")
    ->capture_default_str();
  app->add_option("--config", options->Config, "JSON file of the run's parameters (as run.json)");
  app->add_option("--size", options->Size, "Phantom size: small, medium or large");
  app->add_option("--modality", options->Modality, "Phantom modality: ct or rgb");
  app->add_option("--noise-seed", options->Seed, "Phantom noise seed");
  app->add_option("--noise", options->Noise, "Phantom noise sigma (HU)");
  app->add_option("--spacing", options->Spacing, "Phantom voxel spacing sx,sy,sz (mm)");
  app->add_flag("--fluid-level", options->FluidLevel, "Phantom: gastric fluid below a level");
  app->add_option(
    "--stack-spacing", options->StackSpacing, "Spacing sx,sy,sz (mm) of a folder of 2D slices");
  app->add_option("--series", options->Series, "SeriesInstanceUID in a folder of several series");
  app->add_option("--seed", options->Seeds,
    "Segmentation seed x,y,z[,r] inside the organ (mm; voxel index with --index); repeatable. "
    "The phantom's own seeds are used when none is given");
  app->add_flag("--index", options->Index, "--seed values are voxel indices, not mm");
  app->add_option(
    "--preset", options->Preset, "Segmentation weights: report, itksnap-edge or itksnap-region");
  app->add_option("--mode", options->Mode, "Segmentation speed: edge, threshold or cluster");
  app->add_flag("--no-texture", options->NoTexture,
    "Skip the lapped texture stage (surface-textured.vtp, surface-texture.png)");
  app->add_option("--start", options->Start, "Path start x,y,z (mm, inside the lumen)");
  app->add_option("--end", options->End, "Path end x,y,z (mm, inside the lumen)");
  SetExample(app, "lumen run phantom --out lumen-out --size medium");
  command.App = app;
  command.Run = [options] { Run(*options); };
  return command;
}

} // namespace cli
} // namespace lumen
