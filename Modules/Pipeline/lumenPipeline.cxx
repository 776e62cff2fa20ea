#include "lumenPipeline.h"

#include "lumenError.h"
#include "lumenLog.h"
#include "lumenMaskPieces.h"
#include "lumenMeshIO.h"
#include "lumenOutput.h"
#include "lumenTextureIO.h"
#include "lumenVolumeIO.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkMath.h>
#include <vtkNew.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>

namespace fs = std::filesystem;

namespace lumen
{
namespace pipeline
{

namespace
{

std::string Fixed(double value, int digits)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

std::array<double, 3> SeedsPoint(const Json& seeds, const char* key)
{
  return seeds.at(key).at("point").get<std::array<double, 3>>();
}

/// The phantom's own choices, for what the user left open.
void AdaptToPhantom(RunParameters& parameters, const phantom::Phantom& truth)
{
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
  auto& s = parameters.Segmentation;
  if (parameters.SegmentationModeChosen || s.Mode != "edge")
  {
    return;
  }
  if (parameters.Phantom.FluidLevel && parameters.Phantom.Modality == "ct")
  {
    // Gas and gastric fluid are both lumen, the fat between them (-100 HU) is not: two
    // intensity bands, and the phantom's extra bubble in the fluid (seeds.json).
    s.ApplyGasAndFluidBands();
    for (segmentation::Seed& seed : s.Seeds)
    {
      seed.Radius = std::min(seed.Radius, 10.0);
    }
  }
  if (parameters.Phantom.Modality == "rgb")
  {
    // Edge speed needs one intensity; a colour volume is segmented by its colour clusters.
    s.Mode = "cluster";
    s.ApplyPreset("itksnap-region");
  }
}

/// The mean length of the triangles' sides (each interior edge counted from both sides, which
/// for a closed mesh is the mean edge length), with progress and cancel.
double MeanSideLength(vtkPolyData* surface, const Progress& progress)
{
  vtkCellArray* polys = surface ? surface->GetPolys() : nullptr;
  if (!polys || polys->GetNumberOfCells() == 0)
  {
    return 0.0;
  }
  double sum = 0.0;
  long long sides = 0;
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  vtkIdType cell = 0;
  const vtkIdType cells = polys->GetNumberOfCells();
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cell)
  {
    if (cell % (1 << 17) == 0)
    {
      progress.Report(static_cast<double>(cell) / cells);
    }
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    for (vtkIdType k = 0; k < size; ++k)
    {
      double a[3], b[3];
      surface->GetPoint(ids[k], a);
      surface->GetPoint(ids[(k + 1) % size], b);
      sum += std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
      ++sides;
    }
  }
  progress.Report(1.0);
  return sides > 0 ? sum / sides : 0.0;
}

/// The plane spacings the path tries, in order.
std::vector<double> SpacingsToTry(double configured, double meanEdgeLength)
{
  const double resolution = 2.0 * meanEdgeLength;
  std::vector<double> spacings{ configured };
  for (double factor : { 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0 })
  {
    const double candidate = std::max(configured, resolution) * factor;
    if (candidate > spacings.back() * 1.05)
    {
      spacings.push_back(candidate);
    }
  }
  return spacings;
}

} // namespace

const char* StageName(Stage stage)
{
  switch (stage)
  {
    case Stage::Source:
      return "source";
    case Stage::Segmentation:
      return "segment";
    case Stage::Surface:
      return "surface";
    case Stage::Texture:
      return "texture";
    case Stage::Path:
      return "path";
    case Stage::Evaluation:
      return "evaluation";
  }
  return "?";
}

path::PathResult ComputePathWithRetry(vtkPolyData* surface, path::PathParameters& parameters,
  double meanEdgeLength, const Progress& progress)
{
  parameters.Validate();
  // A mesh of several pieces: the path runs in one of them, chosen once for every attempt.
  std::string component;
  vtkSmartPointer<vtkPolyData> part = path::PathComponent(surface, parameters, component);
  progress.CheckCancelled();
  if (!component.empty())
  {
    log::Warning("path: " + component);
    surface = part;
  }
  if (meanEdgeLength <= 0.0)
  {
    meanEdgeLength = MeanSideLength(surface, progress.Sub(0.0, 0.02, "mesh resolution"));
  }
  const double configured = parameters.PlaneSpacing;
  const std::vector<double> spacings = SpacingsToTry(configured, meanEdgeLength);
  std::string failures;
  for (size_t attempt = 0; attempt < spacings.size(); ++attempt)
  {
    path::PathParameters tried = parameters;
    tried.PlaneSpacing = spacings[attempt];
    const double share = 0.98 / spacings.size();
    const double begin = 0.02 + share * attempt;
    try
    {
      path::PathResult result =
        path::ComputePath(surface, tried, progress.Sub(begin, begin + share));
      parameters = tried;
      if (!component.empty())
      {
        result.Warnings.insert(result.Warnings.begin(), component);
      }
      if (attempt > 0)
      {
        log::Info("path: planes every " + Fixed(tried.PlaneSpacing, 2) + " mm (at " +
          Fixed(configured, 2) + " mm the path did not stay inside the lumen)");
      }
      progress.Report(1.0);
      return result;
    }
    catch (const CancelledError&)
    {
      throw;
    }
    catch (const ParameterError&)
    {
      throw;
    }
    catch (const Error& e)
    {
      failures +=
        (failures.empty() ? "" : "; ") + Fixed(tried.PlaneSpacing, 2) + " mm: " + e.what();
      log::Debug("path: plane spacing " + Fixed(tried.PlaneSpacing, 2) + " mm failed: " + e.what());
    }
  }
  throw Error("path: no plane spacing gave a path that stays inside the lumen (" + failures + ")");
}

RunResult LoadSource(RunParameters& parameters, const Progress& progress)
{
  parameters.Validate();
  RunResult result;
  if (parameters.IsPhantom())
  {
    result.Truth = phantom::Generate(parameters.Phantom, progress);
    result.Volume = result.Truth->Volume;
    AdaptToPhantom(parameters, *result.Truth);
  }
  else
  {
    io::VolumeReadOptions options;
    options.StackSpacing = parameters.StackSpacing;
    options.SeriesUid = parameters.SeriesUid;
    result.Volume = io::ReadVolume(parameters.Source, options, progress);
  }
  progress.CheckCancelled();
  return result;
}

void RunSegmentationStage(
  const RunParameters& parameters, RunResult& result, const Progress& progress)
{
  segmentation::CheckSegmentableSize(
    result.Volume, parameters.IsPhantom() ? std::string("the phantom") : parameters.Source);
  parameters.CheckSeeds();
  result.Segmentation = segmentation::Segment(result.Volume, parameters.Segmentation, progress);
}

void RunSurfaceStage(RunParameters& parameters, RunResult& result, const Progress& progress)
{
  if (!parameters.Surface.Seed && !parameters.Segmentation.Seeds.empty())
  {
    parameters.Surface.Seed = parameters.Segmentation.Seeds.front().Point;
  }
  vtkImageData* image = parameters.Surface.Input == "levelset" ? result.Segmentation.LevelSet
                                                               : result.Segmentation.Mask;
  result.Surface = surface::ExtractSurface(image, parameters.Surface, progress);
}

void RunTextureStage(const RunParameters& parameters, RunResult& result, const Progress& progress)
{
  result.TextureImage = texture::DefaultTexture(parameters.Texture);
  int dims[3];
  result.TextureImage->GetDimensions(dims);
  result.Texture = texture::ApplyLappedTexture(
    result.Surface.Mesh, dims[0], dims[1], nullptr, parameters.Texture, progress, "the surface");
}

namespace
{
/// Where the segmented mask keeps `start` and `end` apart: its 6-connected pieces, and the two
/// voxels of the start's and the end's pieces nearest each other (a breadth-first search over
/// the grid from the start's piece). Empty when both lie in one piece or either is not in the
/// mask (within two voxels).
std::optional<std::string> SeparatedEnds(
  vtkImageData* mask, const Eigen::Vector3d& start, const Eigen::Vector3d& end)
{
  const segmentation::MaskPieces pieces(mask);
  const int from = pieces.At(start), to = pieces.At(end);
  if (from == 0 || to == 0 || from == to)
  {
    return std::nullopt;
  }
  const auto [near, far] = segmentation::NearestAcross(
    pieces, { from }, { to }, std::numeric_limits<double>::infinity(), {});
  if (near < 0)
  {
    return std::nullopt;
  }
  const Eigen::Vector3d a = pieces.Position(near), b = pieces.Position(far);
  const Eigen::Vector3d middle = 0.5 * (a + b);
  return "the segmented lumen is in " + std::to_string(pieces.Count) +
    " pieces, and the end point lies in a piece the start cannot reach: the two pieces come "
    "within " +
    Fixed((a - b).norm(), 1) + " mm of each other near (" + Fixed(middle.x(), 1) + ", " +
    Fixed(middle.y(), 1) + ", " + Fixed(middle.z(), 1) +
    ") mm, a narrow or collapsed stretch the front did not cross; add a seed there (--seed "
    "x,y,z,radius) with a lower --curvature, a higher --upper and a smaller --region-sigma";
}
} // namespace

void RunPathStage(RunParameters& parameters, RunResult& result, const Progress& progress)
{
  // On a branching lumen with no start the path starts at the open end nearest the first seed.
  if (!parameters.Path.Seed && !parameters.Segmentation.Seeds.empty())
  {
    parameters.Path.Seed = parameters.Segmentation.Seeds.front().Point;
  }
  // The resolution measured as `lumen path` measures it, so both try the same spacings.
  try
  {
    result.Path = ComputePathWithRetry(result.Surface.Mesh, parameters.Path, 0.0, progress);
  }
  catch (const lumen::Error&)
  {
    // A mask in pieces (a collapsed stretch the front did not cross) keeps one of them as the
    // surface; the path then fails at an end in another one, which is what to say.
    const auto start = parameters.Path.Start ? parameters.Path.Start : parameters.Path.Seed;
    const std::optional<std::string> separated =
      start && parameters.Path.End && result.Segmentation.Mask
      ? SeparatedEnds(result.Segmentation.Mask, Eigen::Vector3d(start->data()),
          Eigen::Vector3d(parameters.Path.End->data()))
      : std::nullopt;
    if (separated)
    {
      throw lumen::Error("path: " + *separated);
    }
    throw;
  }
}

void RunEvaluationStage(
  const RunParameters& parameters, RunResult& result, const Progress& progress)
{
  if (!result.Truth)
  {
    return;
  }
  const auto masks = segmentation::CompareMasks(
    result.Segmentation.Mask, result.Truth->Mask, progress.Sub(0.0, 0.8));
  const auto pathError =
    path::EvaluatePath(result.Path.Path, result.Truth->Centerline, result.Surface.Mesh);
  Json evaluation;
  evaluation["segmentation"] = masks.ToJson();
  evaluation["path"] = pathError.ToJson();
  if (result.Texture && parameters.Texture.Enabled)
  {
    const texture::TextureStageResult& t = *result.Texture;
    evaluation["texture"] = { { "triangles", t.Triangles }, { "patches", t.Patches },
      { "coverage", t.Coverage }, { "flipped_triangles", t.Flipped },
      { "area_distortion_mean", t.AreaMean }, { "area_distortion_p95", t.AreaP95 },
      { "angle_distortion_mean", t.AngleMean }, { "angle_distortion_p95", t.AngleP95 } };
  }
  result.Evaluation = evaluation;
  progress.Report(1.0);
}

void RunStages(RunParameters& parameters, RunResult& result, const RunCallbacks& callbacks)
{
  const auto begin = [&](Stage stage)
  { return callbacks.Begin ? callbacks.Begin(stage) : Progress(); };
  const auto end = [&](Stage stage)
  {
    if (callbacks.End)
    {
      callbacks.End(stage, parameters, result);
    }
  };
  RunSegmentationStage(parameters, result, begin(Stage::Segmentation));
  end(Stage::Segmentation);
  RunSurfaceStage(parameters, result, begin(Stage::Surface));
  end(Stage::Surface);
  if (parameters.Texture.Enabled)
  {
    RunTextureStage(parameters, result, begin(Stage::Texture));
    end(Stage::Texture);
  }
  RunPathStage(parameters, result, begin(Stage::Path));
  end(Stage::Path);
  if (result.Truth)
  {
    RunEvaluationStage(parameters, result, begin(Stage::Evaluation));
    end(Stage::Evaluation);
  }
}

RunResult ExecuteRun(RunParameters& parameters, const RunCallbacks& callbacks)
{
  RunResult result =
    LoadSource(parameters, callbacks.Begin ? callbacks.Begin(Stage::Source) : Progress());
  if (callbacks.End)
  {
    callbacks.End(Stage::Source, parameters, result);
  }
  RunStages(parameters, result, callbacks);
  return result;
}

void WriteRunParameters(const RunParameters& parameters, const fs::path& folder)
{
  WriteJsonFile(folder / "run.json", parameters.ToJson());
}

std::vector<std::string> RunOutputNames()
{
  return { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp", "seeds.json", "phantom.json",
    "mask.nrrd", "levelset.nrrd", "surface.vtp", "surface-model.vtp", "surface-textured.vtp",
    "surface-texture.png", "centroids.vtp", "path.vtp", "evaluation.json", "run.json" };
}

} // namespace pipeline
} // namespace lumen
