#include "lumenViewerDocument.h"

#include "lumenError.h"
#include "lumenJson.h"
#include "lumenMeshIO.h"
#include "lumenMeshTopology.h"
#include "lumenTextureIO.h"
#include "lumenVolumeIO.h"

#include <vtkPointData.h>

namespace fs = std::filesystem;

namespace lumen
{
namespace viewer
{

namespace
{

bool Has(const fs::path& folder, const char* name)
{
  return fs::is_regular_file(folder / name);
}

/// The lines of `lines` as "name: what" strings.
void AppendLines(
  std::vector<std::string>& out, const std::vector<std::pair<std::string, std::string>>& lines)
{
  for (const auto& line : lines)
  {
    out.push_back(line.first + ": " + line.second);
  }
}

void CheckPathArrays(vtkPolyData* path, const fs::path& file)
{
  vtkPointData* pd = path->GetPointData();
  if (path->GetNumberOfPoints() < 2 || !pd->GetArray("Tangent") || !pd->GetArray("ArcLength") ||
    !(pd->GetNormals() || pd->GetArray("Normals") || pd->GetArray("Normal")))
  {
    throw Error(file.string() +
      ": not a walk-through path (it needs two or more samples with ArcLength, Tangent and "
      "Normals, as lumen path writes)");
  }
}

} // namespace

InputKind ClassifyInput(const fs::path& path)
{
  if (!fs::exists(path))
  {
    throw Error(path.string() + ": no such file or folder");
  }
  if (fs::is_directory(path) && Has(path, "run.json"))
  {
    return InputKind::RunFolder;
  }
  // A single 2D image is a texture; a stack of them comes as a folder.
  if (io::IsTexturePath(path) && !fs::is_directory(path))
  {
    return InputKind::Texture;
  }
  if (io::IsVolumePath(path))
  {
    return InputKind::Volume;
  }
  if (io::IsMeshPath(path))
  {
    const std::string stem = path.stem().string();
    return stem.rfind("path", 0) == 0 ? InputKind::Path : InputKind::Mesh;
  }
  throw Error(
    path.string() + ": not a run folder, volume, mesh, path or texture the viewer can open");
}

Document OpenRunFolder(const fs::path& folder)
{
  if (!Has(folder, "run.json"))
  {
    throw Error(folder.string() + ": no run.json (open a folder written by lumen run)");
  }
  Document d;
  d.Folder = folder;
  d.Parameters = pipeline::RunParameters::FromJson(
    ReadJsonFile(folder / "run.json"), (folder / "run.json").string());
  pipeline::RunResult& r = d.Result;
  if (Has(folder, "volume.nrrd"))
  {
    r.Volume = io::ReadVolume(folder / "volume.nrrd");
  }
  if (Has(folder, "mask.nrrd"))
  {
    r.Segmentation.Mask = io::ReadVolume(folder / "mask.nrrd");
  }
  if (Has(folder, "levelset.nrrd"))
  {
    r.Segmentation.LevelSet = io::ReadVolume(folder / "levelset.nrrd");
  }
  if (Has(folder, "surface.vtp"))
  {
    r.Surface.Mesh = io::ReadMesh(folder / "surface.vtp");
    r.Surface.Quality = surface::AnalyzeSurface(r.Surface.Mesh);
  }
  if (Has(folder, "surface-model.vtp"))
  {
    r.Surface.Decimated = io::ReadMesh(folder / "surface-model.vtp");
  }
  if (Has(folder, "surface-textured.vtp") && Has(folder, "surface-texture.png"))
  {
    texture::TextureStageResult t;
    t.Mesh = io::ReadMesh(folder / "surface-textured.vtp");
    r.Texture = t;
    r.TextureImage = io::ReadTexture(folder / "surface-texture.png");
  }
  if (Has(folder, "centroids.vtp"))
  {
    r.Path.Centroids = io::ReadMesh(folder / "centroids.vtp");
  }
  if (Has(folder, "path.vtp"))
  {
    r.Path.Path = io::ReadMesh(folder / "path.vtp");
    CheckPathArrays(r.Path.Path, folder / "path.vtp");
  }
  if (Has(folder, "evaluation.json"))
  {
    r.Evaluation = ReadJsonFile(folder / "evaluation.json");
  }
  const fs::path keyframes = folder / "path-keyframes.json";
  if (fs::is_regular_file(keyframes))
  {
    d.Keyframes = rendering::WalkThrough::KeyframesFromJson(ReadJsonFile(keyframes));
  }
  if (Has(folder, rendering::BookmarksFileName))
  {
    d.Bookmarks = rendering::LoadBookmarks(folder / rendering::BookmarksFileName);
  }
  return d;
}

Document OpenVolume(const fs::path& path)
{
  Document d;
  d.Parameters.Source = path.string();
  d.Result.Volume = io::ReadVolume(path);
  return d;
}

Document NewPhantomDocument(const std::string& size)
{
  Document d;
  d.Parameters.Phantom.Size = size;
  d.Parameters.Phantom.Validate();
  return d;
}

void OpenMesh(Document& document, const fs::path& path)
{
  vtkSmartPointer<vtkPolyData> mesh = io::ReadMesh(path);
  if (mesh->GetNumberOfPolys() == 0)
  {
    throw Error(path.string() + ": no triangles to show");
  }
  const surface::SurfaceQuality quality = surface::AnalyzeSurface(mesh);
  // Components, holes and winding in the words `lumen path` uses; the rest from the analysis.
  std::vector<std::string> problems;
  const std::string topology = mesh::TopologyWarning(mesh::DescribeTopology(mesh), path.string());
  if (!topology.empty())
  {
    problems.push_back(topology);
  }
  for (const std::string& problem : quality.Problems())
  {
    if (problem.find("non-manifold") != std::string::npos ||
      problem.find("degenerate") != std::string::npos)
    {
      problems.push_back(path.string() + ": " + problem);
    }
  }
  for (const std::string& problem : problems)
  {
    document.Warnings.push_back(problem +
      " (the model and external views show it; the path and the fly-through need a closed "
      "surface)");
  }
  document.Result.Surface = surface::SurfaceResult();
  document.Result.Surface.Mesh = mesh;
  document.Result.Surface.Quality = quality;
  document.Result.Texture.reset();
  document.Result.TextureImage = nullptr;
  document.Result.Path = path::PathResult();
}

void OpenPath(Document& document, const fs::path& path)
{
  if (!document.Result.Surface.Mesh)
  {
    throw Error(path.string() + ": open a surface (or a run) before its path");
  }
  vtkSmartPointer<vtkPolyData> walk = io::ReadMesh(path);
  CheckPathArrays(walk, path);
  document.Result.Path.Path = walk;
  const fs::path keyframes = rendering::KeyframesFileFor(path);
  document.Keyframes.clear();
  if (fs::is_regular_file(keyframes))
  {
    document.Keyframes = rendering::WalkThrough::KeyframesFromJson(ReadJsonFile(keyframes));
  }
}

void OpenTexture(Document& document, const fs::path& path)
{
  if (!document.Result.Texture || !document.Result.Texture->Mesh ||
    !document.Result.Texture->Mesh->GetPointData()->GetTCoords())
  {
    throw Error(path.string() +
      ": no textured surface to map it on (run the texture stage or open a run with "
      "surface-textured.vtp)");
  }
  document.Result.TextureImage = io::ReadTexture(path);
}

std::vector<std::string> SaveDocument(Document& document, const fs::path& folder)
{
  fs::create_directories(folder);
  const pipeline::RunResult& r = document.Result;
  std::vector<std::string> lines;
  const std::vector<fs::path> inputs = document.Parameters.IsPhantom()
    ? std::vector<fs::path>{}
    : std::vector<fs::path>{ document.Parameters.Source };
  using pipeline::Stage;
  if (r.Volume && (r.Truth || !document.Parameters.IsPhantom()))
  {
    AppendLines(
      lines, pipeline::WriteStageOutputs(Stage::Source, document.Parameters, r, folder, inputs));
  }
  if (r.Segmentation.Mask && r.Segmentation.LevelSet)
  {
    AppendLines(lines,
      pipeline::WriteStageOutputs(Stage::Segmentation, document.Parameters, r, folder, inputs));
  }
  if (r.Surface.Mesh)
  {
    AppendLines(
      lines, pipeline::WriteStageOutputs(Stage::Surface, document.Parameters, r, folder, inputs));
  }
  if (r.Texture && r.TextureImage)
  {
    AppendLines(
      lines, pipeline::WriteStageOutputs(Stage::Texture, document.Parameters, r, folder, inputs));
  }
  if (r.Path.Path && r.Path.Centroids)
  {
    AppendLines(
      lines, pipeline::WriteStageOutputs(Stage::Path, document.Parameters, r, folder, inputs));
  }
  AppendLines(
    lines, pipeline::WriteStageOutputs(Stage::Evaluation, document.Parameters, r, folder, inputs));
  pipeline::WriteRunParameters(document.Parameters, folder);
  lines.push_back("run.json: the parameters (lumen run --config reproduces the run)");
  if (r.Path.Path)
  {
    rendering::WalkThrough walk(r.Path.Path);
    walk.SetKeyframes(document.Keyframes);
    walk.SaveKeyframes(folder / "path-keyframes.json");
    lines.push_back("path-keyframes.json: " + std::to_string(document.Keyframes.size()) +
      " walk-through keyframes");
  }
  rendering::SaveBookmarks(document.Bookmarks, folder / rendering::BookmarksFileName);
  lines.push_back(std::string(rendering::BookmarksFileName) + ": " +
    std::to_string(document.Bookmarks.size()) + " bookmarks");
  document.Folder = folder;
  return lines;
}

pipeline::Stage FirstMissingStage(const Document& document)
{
  using pipeline::Stage;
  const pipeline::RunResult& r = document.Result;
  if (!r.Volume)
  {
    return Stage::Source;
  }
  if (!r.Segmentation.LevelSet && !r.Surface.Mesh)
  {
    return Stage::Segmentation;
  }
  if (!r.Surface.Mesh)
  {
    return Stage::Surface;
  }
  if (document.Parameters.Texture.Enabled && !r.Texture)
  {
    return Stage::Texture;
  }
  if (!r.Path.Path)
  {
    return Stage::Path;
  }
  return Stage::Evaluation;
}

} // namespace viewer
} // namespace lumen
