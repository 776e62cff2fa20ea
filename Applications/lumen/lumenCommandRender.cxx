// lumen render: pictures and videos of a run offscreen, through the Rendering module's scene (the
// same calls the viewer makes): the model, external, internal (endoscope) and walk-through views
// as PNG, or the walk-through flown into an Ogg Theora video. Needs an X display (xvfb-run -a).
#include "lumenCli.h"
#include "lumenCoverageStudy.h"
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenMeshIO.h"
#include "lumenMeshTopology.h"
#include "lumenOutput.h"
#include "lumenRenderWindow.h"
#include "lumenScene.h"
#include "lumenSceneExport.h"
#include "lumenSurface.h"
#include "lumenTextureIO.h"
#include "lumenUnfoldedView.h"
#include "lumenVolumeIO.h"

#include <vtkCleanPolyData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <filesystem>
#include <memory>
#include <optional>

namespace
{
namespace fs = std::filesystem;
using lumen::rendering::View;

struct RenderOptions
{
  std::string Surface;
  std::string Run;
  std::string Model;
  std::string Path;
  std::string Texture;
  std::string Volume;
  std::string View = "model";
  std::optional<double> At;
  std::optional<double> AtFraction;
  std::string Size = "1024x768";
  double FieldOfView = lumen::rendering::SceneOptions().FieldOfView;
  bool Translucent = false;
  std::string Out;
  std::string Video;
  std::string Keyframes;
  lumen::rendering::VideoParameters VideoParameters;
};

std::pair<int, int> ParseSize(const std::string& text)
{
  const size_t x = text.find('x');
  try
  {
    size_t used = 0;
    const int width = std::stoi(text.substr(0, x), &used);
    if (x != std::string::npos && used == x)
    {
      size_t usedHeight = 0;
      const int height = std::stoi(text.substr(x + 1), &usedHeight);
      if (usedHeight == text.size() - x - 1)
      {
        return { width, height };
      }
    }
  }
  catch (const std::exception&)
  {
  }
  throw lumen::ParameterError(
    "--size '" + text + "': expected WIDTHxHEIGHT in pixels, e.g. 800x600");
}

/// The files of the scene: those named, or a `lumen run` output folder's.
struct SceneFiles
{
  fs::path Surface, Model, Textured, Texture, Path, Volume;
};

SceneFiles FindFiles(const RenderOptions& o)
{
  SceneFiles files;
  if (!o.Run.empty())
  {
    const fs::path run = o.Run;
    if (!fs::is_directory(run))
    {
      throw lumen::Error("--run '" + o.Run + "': not a folder (give a lumen run output folder)");
    }
    const auto existing = [&](const char* name)
    { return fs::exists(run / name) ? run / name : fs::path(); };
    files.Surface = run / "surface.vtp";
    files.Model = existing("surface-model.vtp");
    files.Textured = existing("surface-textured.vtp");
    files.Texture = files.Textured.empty() ? fs::path() : existing("surface-texture.png");
    files.Path = existing("path.vtp");
    files.Volume = existing("volume.nrrd");
  }
  if (!o.Surface.empty())
  {
    files.Surface = o.Surface;
  }
  if (files.Surface.empty())
  {
    throw lumen::ParameterError("SURFACE is required (or --run FOLDER)");
  }
  for (const auto& [given, file] : { std::make_pair(&o.Model, &files.Model),
         std::make_pair(&o.Path, &files.Path), std::make_pair(&o.Volume, &files.Volume) })
  {
    if (!given->empty())
    {
      *file = *given;
    }
  }
  if (!o.Texture.empty())
  {
    files.Texture = o.Texture;
    files.Textured = files.Surface; // SURFACE carries the texture coordinates
  }
  return files;
}

lumen::rendering::SceneData ReadScene(const SceneFiles& files)
{
  lumen::rendering::SceneData data;
  data.Surface = lumen::io::ReadMesh(files.Surface); // its shape: CheckClosed
  if (!files.Model.empty())
  {
    data.Model = lumen::io::ReadMesh(files.Model);
  }
  if (!files.Textured.empty())
  {
    data.Textured =
      files.Textured == files.Surface ? data.Surface : lumen::io::ReadMesh(files.Textured);
    data.Texture = lumen::io::ReadTexture(files.Texture);
  }
  if (!files.Path.empty())
  {
    data.Path = lumen::io::ReadMesh(files.Path);
  }
  if (!files.Volume.empty())
  {
    data.Volume = lumen::io::ReadVolume(files.Volume);
  }
  return data;
}

/// From inside, an open surface shows the outside through its holes: an error for the views
/// from inside the lumen, a warning for those from outside. An untextured surface (a textured one
/// is cut open along its seams) is described too: its pieces, holes and winding, in the same line.
void CheckClosed(vtkPolyData* surface, const fs::path& file, View view, bool video, bool describe)
{
  // A textured mesh repeats the points at patch borders: its geometry is what must be closed.
  vtkSmartPointer<vtkPolyData> geometry = surface;
  if (surface->GetPointData()->GetTCoords())
  {
    vtkNew<vtkCleanPolyData> merge;
    merge->SetInputData(surface);
    merge->PointMergingOn();
    merge->SetTolerance(0.0);
    merge->Update();
    geometry = merge->GetOutput();
  }
  // Described, the shape's boundary edges are the ones AnalyzeSurface would count.
  std::string shape;
  vtkIdType boundaryEdges = 0;
  if (describe)
  {
    const lumen::mesh::MeshTopology topology = lumen::mesh::DescribeTopology(geometry);
    shape = lumen::mesh::TopologyWarning(topology, file.string());
    boundaryEdges = topology.BoundaryEdges;
  }
  else
  {
    boundaryEdges = lumen::surface::AnalyzeSurface(geometry).BoundaryEdges;
  }
  if (boundaryEdges == 0)
  {
    if (!shape.empty())
    {
      lumen::log::Warning(shape);
    }
    return;
  }
  const std::string problem = "'" + file.string() + "' is open (" + std::to_string(boundaryEdges) +
    " boundary edges bound its holes)";
  const std::string detail = shape.empty() ? "" : "; " + shape;
  if (video || view == View::Internal || view == View::Walk)
  {
    throw lumen::Error(
      problem + ": a view from inside it would look out through the holes" + detail);
  }
  lumen::log::Warning(problem + detail);
}

/// The unfolded view: an image computed on the CPU (no display needed), one row per path sample
/// and one column per degree around the path.
void RenderUnfolded(const RenderOptions& o)
{
  if (!o.Video.empty() || o.Out.empty())
  {
    throw lumen::ParameterError("--view unfolded writes a picture: give --out unfolded.png");
  }
  const fs::path out = o.Out;
  if (out.extension() != ".png")
  {
    throw lumen::ParameterError("--out '" + o.Out + "': a picture is written as .png");
  }
  const SceneFiles files = FindFiles(o);
  if (files.Path.empty())
  {
    throw lumen::ParameterError("--path: the unfolded view needs a walk-through path");
  }
  lumen::CheckOutputNotInput(out, { files.Surface, files.Textured, files.Texture, files.Path });
  const lumen::rendering::SceneData data = ReadScene(files);
  lumen::rendering::UnfoldedViewColouring colouring;
  colouring.Texture = data.Textured ? data.Texture.Get() : nullptr;
  vtkPolyData* wall = data.Textured ? data.Textured.Get() : data.Surface.Get();
  lumen::rendering::CheckPathInside(data.Surface, data.Path);
  const auto unfolded = lumen::rendering::ComputeUnfoldedView(wall, data.Path, {}, colouring);
  lumen::OutputTransaction transaction(out.has_parent_path() ? out.parent_path() : ".");
  lumen::io::WriteTexture(unfolded.Image, transaction.Stage(out.filename().string()));
  transaction.Commit();
  lumen::log::Info("wrote " + out.string() + " (unfolded view, " +
    std::to_string(unfolded.Columns) + " angles x " + std::to_string(unfolded.Rows) +
    " path samples)");
}

void RunRender(const RenderOptions& o)
{
  if (o.View == "unfolded")
  {
    RenderUnfolded(o);
    return;
  }
  const View view = lumen::rendering::ParseView(o.View, "--view");
  if (o.Out.empty() == o.Video.empty())
  {
    throw lumen::ParameterError("give one of --out shot.png and --video walk.ogv");
  }
  if (o.At && o.AtFraction)
  {
    throw lumen::ParameterError("--at and --at-fraction: give one of them");
  }
  if (o.AtFraction && !(*o.AtFraction >= 0.0 && *o.AtFraction <= 1.0))
  {
    throw lumen::ParameterError("--at-fraction: must be in [0, 1]");
  }
  const auto [width, height] = ParseSize(o.Size);
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
  {
    throw lumen::ParameterError("--size " + o.Size + ": each side must be in [1, 16384] pixels");
  }
  const fs::path out = o.Out.empty() ? fs::path(o.Video) : fs::path(o.Out);
  const std::string extension = out.extension().string();
  if (!o.Out.empty() && extension != ".png")
  {
    throw lumen::ParameterError("--out '" + o.Out + "': a picture is written as .png");
  }
  if (!o.Video.empty() && extension != ".ogv")
  {
    throw lumen::ParameterError(
      "--video '" + o.Video + "': the video is written as .ogv (Ogg Theora)");
  }
  lumen::rendering::VideoParameters video = o.VideoParameters;
  video.Width = width;
  video.Height = height;
  if (!o.Video.empty())
  {
    video.Validate();
  }
  const SceneFiles files = FindFiles(o);
  std::vector<fs::path> inputs;
  for (const fs::path& file :
    { files.Surface, files.Model, files.Textured, files.Texture, files.Path, files.Volume })
  {
    if (!file.empty())
    {
      inputs.push_back(file);
    }
  }
  lumen::CheckOutputNotInput(out, inputs, o.Out.empty() ? "--video" : "--out");
  std::string noDisplay;
  if (!lumen::rendering::HasDisplay(&noDisplay))
  {
    throw lumen::Error(noDisplay);
  }

  lumen::rendering::SceneOptions sceneOptions;
  sceneOptions.FieldOfView = o.FieldOfView;
  sceneOptions.TranslucentLumen = o.Translucent;
  lumen::rendering::SceneData data = ReadScene(files);
  CheckClosed(data.Surface, files.Surface, view, !o.Video.empty(), files.Textured != files.Surface);
  const lumen::rendering::Scene scene(data, sceneOptions);
  if (!o.Video.empty())
  {
    // The keyframes given, or those saved beside the path.
    fs::path keyframes = o.Keyframes;
    if (keyframes.empty() && !files.Path.empty() &&
      fs::exists(lumen::rendering::KeyframesFileFor(files.Path)))
    {
      keyframes = lumen::rendering::KeyframesFileFor(files.Path);
    }
    if (!keyframes.empty())
    {
      lumen::rendering::WalkThrough walk(scene.GetPath());
      walk.LoadKeyframes(keyframes);
      video.Keyframes = walk.GetKeyframes();
    }
    lumen::cli::ProgressPrinter printer("video");
    lumen::rendering::WriteWalkThroughVideo(scene, video, out, printer.GetProgress());
    printer.Finish();
    lumen::log::Info("wrote " + out.string() + " (" + std::to_string(video.Frames) + " frames at " +
      std::to_string(video.Rate) + " fps, " + std::to_string(width) + " x " +
      std::to_string(height) + ")");
    return;
  }
  const double length = scene.GetPathLength();
  const double at = o.At ? *o.At : (o.AtFraction ? *o.AtFraction * length : 0.0);
  lumen::rendering::WriteScreenshot(scene, view, at, width, height, out);
  lumen::log::Info("wrote " + out.string() + " (" + lumen::rendering::ViewName(view) + " view, " +
    std::to_string(width) + " x " + std::to_string(height) + ")");
}

} // namespace

lumen::cli::Command lumen::cli::AddRenderCommand(CLI::App& parent)
{
  auto options = std::make_shared<RenderOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("render",
    "Render a view of a run offscreen to a PNG (model, external, internal, walk), or fly the "
    "walk-through into an Ogg Theora video; needs an X display (xvfb-run -a)");
  app->add_option("SURFACE", options->Surface,
    "Lumen surface (.vtp, ...); with --texture, a surface with lapped texture coordinates");
  app->add_option("--run", options->Run,
    "A lumen run output folder: its surface, model copy, textured surface, path and volume");
  app->add_option("--model", options->Model, "Decimated copy for the model view");
  app->add_option("--path", options->Path, "Walk-through path (.vtp with frames)");
  app->add_option("--texture", options->Texture,
    "Texture image for SURFACE's texture coordinates (internal and walk views)");
  app->add_option("--volume", options->Volume, "The CT, for the bones in the external view");
  app
    ->add_option("--view", options->View,
      "model, external, internal, walk or unfolded (the wall laid flat along the path)")
    ->capture_default_str();
  RecordFlag(app, "at",
    app->add_option("--at", options->At, "Endoscope position: arc length along the path (mm)"));
  app->add_option(
    "--at-fraction", options->AtFraction, "Endoscope position: fraction of the path's length");
  RecordFlag(app, "size",
    app->add_option("--size", options->Size, "Image size WIDTHxHEIGHT (pixels)")
      ->capture_default_str());
  app->add_option("--fov", options->FieldOfView, "Endoscope field of view (degrees, 30-170)")
    ->capture_default_str();
  app->add_flag("--translucent", options->Translucent, "External view: a translucent lumen");
  app->add_option("--out", options->Out, "Picture to write (.png)");
  app->add_option(
    "--video", options->Video, "Walk-through video to write (.ogv) instead of a picture");
  app->add_option("--frames", options->VideoParameters.Frames, "Video frames over the whole path")
    ->capture_default_str();
  app->add_option("--fps", options->VideoParameters.Rate, "Video frames per second")
    ->capture_default_str();
  app->add_flag(
    "--reverse", options->VideoParameters.Reverse, "Video: fly from the path's end to its start");
  app->add_option("--keyframes", options->Keyframes,
    "Video: camera keyframes (JSON; default: path-keyframes.json beside the path when there is "
    "one)");
  SetExample(app,
    "lumen render --run lumen-out --view internal --at-fraction 0.1 --out inside.png\n"
    "  lumen render --run lumen-out --video walk.ogv --frames 300 --size 640x480");
  command.App = app;
  command.Run = [options] { RunRender(*options); };
  return command;
}
