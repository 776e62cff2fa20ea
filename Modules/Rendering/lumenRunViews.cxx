#include "lumenRunViews.h"

#include "lumenCoverageStudy.h"
#include "lumenOutput.h"
#include "lumenSceneExport.h"

#include "lumenTextureIO.h"
#include "lumenUnfoldedView.h"
#include <vtkCellData.h>
#include <vtkDataArray.h>

#include <cstdio>

namespace lumen
{
namespace rendering
{

SceneData SceneFromRun(const pipeline::RunResult& result)
{
  SceneData data;
  data.Surface = result.Surface.Mesh;
  data.Model = result.Surface.Decimated;
  if (result.Texture && result.TextureImage)
  {
    data.Textured = result.Texture->Mesh;
    data.Texture = result.TextureImage;
  }
  data.Path = result.Path.Path;
  data.Volume = result.Volume;
  return data;
}

std::vector<std::pair<std::string, std::string>> WriteRunCoverage(
  const pipeline::RunResult& result, const std::filesystem::path& folder, const Progress& progress)
{
  const CoverageStudy study = RunCoverageStudy(
    result.Surface.Mesh, result.Path.Path, {}, {}, progress.Sub(0.0, 0.8, "coverage"));
  // The unfolded wall in the lapped texture's colours where there is one, unseen wall in red.
  const bool textured = result.Texture && result.TextureImage;
  vtkPolyData* wall = textured ? result.Texture->Mesh.Get() : result.Surface.Mesh.Get();
  std::vector<unsigned char> seen;
  vtkDataArray* flags = study.SeenSurface->GetCellData()->GetArray("Seen");
  for (vtkIdType i = 0; flags && i < flags->GetNumberOfTuples(); ++i)
  {
    seen.push_back(flags->GetComponent(i, 0) != 0.0);
  }
  UnfoldedViewColouring colouring;
  colouring.Texture = textured ? result.TextureImage.Get() : nullptr;
  colouring.Seen = textured && result.Texture->OverlayCells > 0 ? nullptr : &seen;
  progress.Report(0.8);
  const UnfoldedView unfolded = ComputeUnfoldedView(wall, result.Path.Path, {}, colouring);
  progress.CheckCancelled();
  OutputTransaction transaction(folder);
  WriteJsonFile(transaction.Stage("coverage.json"), study.ToJson());
  io::WriteTexture(unfolded.Image, transaction.Stage("view-unfolded.png"));
  transaction.Commit();
  progress.Report(1.0);
  char line[160];
  std::snprintf(line, sizeof(line),
    "surface seen by the walk-through: %.1f %% one way, %.1f %% both ways, %.1f %% after %d "
    "unseen patches",
    100.0 * study.OneWay.AreaFraction(), 100.0 * study.BothWays.AreaFraction(),
    100.0 * study.AfterVisits.AreaFraction(), study.Visits.PatchesVisited);
  return { { "coverage.json", line },
    { "view-unfolded.png",
      "the wall cut open along the path and laid flat (" + std::to_string(unfolded.Columns) +
        " angles x " + std::to_string(unfolded.Rows) + " path samples), unseen wall in red" } };
}

std::vector<std::pair<std::string, std::string>> WriteRunViews(
  const pipeline::RunResult& result, const std::filesystem::path& folder, int width, int height)
{
  const Scene scene(SceneFromRun(result));
  const double at = RunViewFraction * scene.GetPathLength();
  WriteScreenshot(scene, View::Model, at, width, height, folder / "view-model.png");
  WriteScreenshot(scene, View::External, at, width, height, folder / "view-external.png");
  WriteScreenshot(scene, View::Internal, at, width, height, folder / "view-internal.png");
  return { { "view-model.png", "the model view: the decimated surface from the front" },
    { "view-external.png",
      std::string("the external view: the surface") + (scene.HasBones() ? " and the bones" : "") +
        " from the front" },
    { "view-internal.png", "the endoscope's view a tenth of the way along the path" } };
}

} // namespace rendering
} // namespace lumen
