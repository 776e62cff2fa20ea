#include "lumenRunViews.h"

#include "lumenSceneExport.h"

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

std::vector<std::pair<std::string, std::string>> WriteRunViews(
  const pipeline::RunResult& result, const std::filesystem::path& folder, int width, int height)
{
  const Scene scene(SceneFromRun(result));
  const double at = RunViewFraction * scene.GetPathLength();
  WriteScreenshot(scene, View::Model, at, width, height, folder / "view-model.png");
  WriteScreenshot(scene, View::External, at, width, height, folder / "view-external.png");
  WriteScreenshot(scene, View::Internal, at, width, height, folder / "view-internal.png");
  return { { "view-model.png",
             "the model view: the decimated surface and the path, from the front" },
    { "view-external.png",
      std::string("the external view: the surface") + (scene.HasBones() ? " and the bones" : "") +
        " from the front" },
    { "view-internal.png", "the endoscope's view a tenth of the way along the path" } };
}

} // namespace rendering
} // namespace lumen
