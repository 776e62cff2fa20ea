// The files of each stage of a run, under the names `lumen run` writes, with a line each saying
// what it is (the CLI's summary, the viewer's "Save results").
#include "lumenPipeline.h"

#include "lumenError.h"
#include "lumenMeshIO.h"
#include "lumenOutput.h"
#include "lumenTextureIO.h"
#include "lumenVolumeIO.h"

#include <cstdio>

namespace fs = std::filesystem;

namespace lumen
{
namespace pipeline
{

namespace
{

using Lines = std::vector<std::pair<std::string, std::string>>;

std::string Fixed(double value, int digits)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

Lines WriteSource(const RunParameters& parameters, const RunResult& result, const fs::path& folder,
  const std::vector<fs::path>& inputs)
{
  if (result.Truth)
  {
    phantom::WritePhantom(*result.Truth, folder);
    return { { "volume.nrrd",
               "phantom " + parameters.Phantom.Modality + " volume (" + parameters.Phantom.Size +
                 ")" },
      { "truth-mask.nrrd", "ground-truth lumen mask" },
      { "truth-centerline.vtp", "ground-truth centreline (mm)" },
      { "seeds.json", "suggested seeds and the path's two ends" },
      { "phantom.json", "phantom parameters" } };
  }
  OutputTransaction transaction(folder, inputs);
  io::WriteVolume(result.Volume, transaction.Stage("volume.nrrd"));
  transaction.Commit();
  return { { "volume.nrrd", "the source volume in the run's working format" } };
}

Lines WriteSegmentation(
  const RunResult& result, const fs::path& folder, const std::vector<fs::path>& inputs)
{
  OutputTransaction transaction(folder, inputs);
  io::WriteVolume(result.Segmentation.Mask, transaction.Stage("mask.nrrd"));
  io::WriteVolume(result.Segmentation.LevelSet, transaction.Stage("levelset.nrrd"));
  transaction.Commit();
  const auto& stats = result.Segmentation.Statistics;
  return { { "mask.nrrd",
             "lumen mask, " + Fixed(stats.VolumeMl, 1) + " mL, " +
               std::to_string(stats.Iterations) + " iterations" },
    { "levelset.nrrd", "level set (negative inside)" } };
}

Lines WriteSurface(
  const RunResult& result, const fs::path& folder, const std::vector<fs::path>& inputs)
{
  const surface::SurfaceResult& s = result.Surface;
  OutputTransaction transaction(folder, inputs);
  io::WriteMesh(s.Mesh, transaction.Stage("surface.vtp"));
  if (s.Decimated)
  {
    io::WriteMesh(s.Decimated, transaction.Stage("surface-model.vtp"));
  }
  transaction.Commit();
  const auto& q = s.Quality;
  Lines lines{ { "surface.vtp",
    std::to_string(q.Triangles) + " triangles, " + (q.Closed ? "closed" : "open") +
      (q.Manifold ? ", manifold" : ", non-manifold") + ", genus " + std::to_string(q.Genus) } };
  if (s.Decimated)
  {
    lines.push_back({ "surface-model.vtp",
      "decimated copy for the model view (" + std::to_string(s.Decimated->GetNumberOfPolys()) +
        " triangles)" });
  }
  return lines;
}

Lines WriteTexture(
  const RunResult& result, const fs::path& folder, const std::vector<fs::path>& inputs)
{
  if (!result.Texture || !result.TextureImage)
  {
    throw Error("texture: no result to write (the stage did not run)");
  }
  const texture::TextureStageResult& t = *result.Texture;
  OutputTransaction transaction(folder, inputs);
  io::WriteMesh(t.Mesh, transaction.Stage("surface-textured.vtp"));
  io::WriteTexture(result.TextureImage, transaction.Stage("surface-texture.png"));
  transaction.Commit();
  return { { "surface-textured.vtp",
             "lapped texture coordinates: " + std::to_string(t.Patches) + " patches, " +
               Fixed(100.0 * t.Coverage, 1) + " % of triangles covered, " +
               std::to_string(t.Flipped) + " flipped" },
    { "surface-texture.png", "the mucosa texture the coordinates map into" } };
}

Lines WritePath(
  const RunResult& result, const fs::path& folder, const std::vector<fs::path>& inputs)
{
  OutputTransaction transaction(folder, inputs);
  io::WriteMesh(result.Path.Centroids, transaction.Stage("centroids.vtp"));
  io::WriteMesh(result.Path.Path, transaction.Stage("path.vtp"));
  transaction.Commit();
  return { { "centroids.vtp",
             std::to_string(result.Path.Centroids->GetNumberOfPoints()) +
               " cross-section centroids" },
    { "path.vtp",
      "walk-through path, " + std::to_string(result.Path.Path->GetNumberOfPoints()) +
        " samples with frames" } };
}

} // namespace

std::vector<std::pair<std::string, std::string>> WriteStageOutputs(Stage stage,
  const RunParameters& parameters, const RunResult& result, const fs::path& folder,
  const std::vector<fs::path>& inputs)
{
  switch (stage)
  {
    case Stage::Source:
      return WriteSource(parameters, result, folder, inputs);
    case Stage::Segmentation:
      return WriteSegmentation(result, folder, inputs);
    case Stage::Surface:
      return WriteSurface(result, folder, inputs);
    case Stage::Texture:
      return WriteTexture(result, folder, inputs);
    case Stage::Path:
      return WritePath(result, folder, inputs);
    case Stage::Evaluation:
      if (result.Evaluation.is_null())
      {
        return {};
      }
      CheckOutputNotInput(folder / "evaluation.json", inputs);
      WriteJsonFile(folder / "evaluation.json", result.Evaluation);
      return { { "evaluation.json", "comparison with the phantom's ground truth" } };
  }
  return {};
}

} // namespace pipeline
} // namespace lumen
