// lumen texture MESH --out textured.vtp: lapped texture coordinates for a mesh (the 2013 report's
// §4.3, Praun et al.'s lapped textures), printed with their metrics (coverage, flipped triangles,
// area and angle distortion). lumen texture --generate --out mucosa.png: the stochastic, tileable
// mucosa texture the mapping uses when no --texture is given.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenMeshCheck.h"
#include "lumenMeshIO.h"
#include "lumenMucosaTexture.h"
#include "lumenOutput.h"
#include "lumenPipeline.h"
#include "lumenTextureIO.h"
#include "lumenTextureStage.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

namespace
{

using lumen::texture::TextureStageParameters;

struct TextureOptions
{
  TextureOptions(CLI::App* app)
    : Flags(app)
  {
  }
  std::string Input;
  std::string Output;
  std::string Config;
  std::string Texture;
  std::string Alpha;
  bool Generate = false;
  bool Splotch = false;
  lumen::cli::ParameterFlags<TextureStageParameters> Flags;
};

/// --config (a run.json or the texture's own parameters), then the flags given.
TextureStageParameters EffectiveParameters(const TextureOptions& options)
{
  TextureStageParameters parameters =
    lumen::pipeline::ReadStageParameters<TextureStageParameters>(options.Config, "texture");
  options.Flags.Apply(parameters);
  parameters.Validate();
  return parameters;
}

std::string Lower(const std::filesystem::path& path)
{
  std::string s = path.extension().string();
  std::transform(s.begin(), s.end(), s.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string Fixed(double v, int digits)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

void RunGenerate(const TextureOptions& options, const TextureStageParameters& p)
{
  const std::filesystem::path output = options.Output;
  if (!options.Input.empty())
  {
    throw lumen::ParameterError(
      "--generate makes a texture image and takes no MESH (got '" + options.Input + "')");
  }
  if (!options.Texture.empty() || !options.Alpha.empty())
  {
    throw lumen::ParameterError("--texture and --alpha apply to mapping a mesh, not to --generate");
  }
  if (Lower(output) != ".png")
  {
    throw lumen::ParameterError(
      "--out '" + output.string() + "': --generate writes a PNG image (.png)");
  }
  vtkSmartPointer<vtkImageData> image;
  std::string what = "mucosa texture";
  if (options.Splotch)
  {
    // Opaque over a patch (its diameter in texels over the square's), fading out beyond it.
    const double inner = p.PatchSize * p.TexelsPerMm / p.TextureSize;
    if (inner >= 0.95)
    {
      throw lumen::ParameterError("patch_size",
        Fixed(p.PatchSize, 2) + " mm at " + Fixed(p.TexelsPerMm, 2) + " texels/mm is " +
          Fixed(p.PatchSize * p.TexelsPerMm, 0) +
          " texels: no room to fade inside a texture_size " + std::to_string(p.TextureSize) +
          " splotch mask (make it at least " +
          std::to_string(static_cast<int>(std::ceil(p.PatchSize * p.TexelsPerMm / 0.75))) + ")");
    }
    image = lumen::texture::GenerateSplotchMask(p.TextureSize, inner, p.Seed);
    what = "splotch alpha mask, opaque to " + Fixed(100.0 * inner, 0) + " % of the circle";
  }
  else
  {
    image = lumen::texture::DefaultTexture(p);
  }
  lumen::OutputTransaction transaction(output.has_parent_path() ? output.parent_path() : ".");
  lumen::io::WriteTexture(image, transaction.Stage(output.filename().string()));
  transaction.Commit();
  lumen::log::Info("wrote " + output.string() + " (" + std::to_string(p.TextureSize) + " x " +
    std::to_string(p.TextureSize) + " " + what + ", seed " + std::to_string(p.Seed) + ")");
}

void RunTexture(const TextureOptions& options)
{
  const TextureStageParameters parameters = EffectiveParameters(options);
  if (options.Generate)
  {
    RunGenerate(options, parameters);
    return;
  }
  if (options.Input.empty())
  {
    throw lumen::ParameterError("MESH is required (or --generate to make a texture image)");
  }
  const std::filesystem::path input = options.Input;
  const std::filesystem::path output = options.Output;
  std::vector<std::filesystem::path> inputs{ input };
  if (!options.Config.empty())
  {
    inputs.push_back(options.Config);
  }
  if (!options.Texture.empty())
  {
    inputs.push_back(options.Texture);
  }
  if (!options.Alpha.empty())
  {
    if (options.Texture.empty())
    {
      throw lumen::ParameterError("--alpha '" + options.Alpha +
        "' needs --texture (the image it "
        "is the alpha channel of)");
    }
    inputs.push_back(options.Alpha);
  }
  lumen::CheckOutputNotInput(output, inputs, "--out");
  if (!lumen::io::IsMeshPath(output) || Lower(output) == ".3ds")
  {
    throw lumen::ParameterError("--out '" + output.string() +
      "': unknown mesh extension (write .vtp, which keeps the texture coordinates and PatchId)");
  }
  if (Lower(output) != ".vtp" && Lower(output) != ".vtk")
  {
    lumen::log::Warning("'" + output.string() +
      "' keeps the texture coordinates but not the PatchId and distortion arrays; use .vtp");
  }
  if (!std::filesystem::exists(input))
  {
    throw lumen::Error("cannot read '" + input.string() + "': no such file");
  }
  // The texture (read before the slow part, so a bad one fails fast).
  vtkSmartPointer<vtkImageData> texture;
  if (!options.Texture.empty())
  {
    texture = options.Alpha.empty() ? lumen::io::ReadTexture(options.Texture)
                                    : lumen::io::ReadTexture(options.Texture, options.Alpha);
  }
  else
  {
    texture = lumen::texture::DefaultTexture(parameters);
  }
  int dims[3];
  texture->GetDimensions(dims);

  lumen::mesh::MeshCheckReport check;
  auto mesh = lumen::mesh::CheckSurfaceMesh(lumen::io::ReadMesh(input), input.string(), &check);
  if (mesh->GetNumberOfPolys() == 0)
  {
    throw lumen::Error("'" + input.string() + "' has no triangles to texture");
  }

  if (parameters.PatchSize * parameters.TexelsPerMm > std::min(dims[0], dims[1]))
  {
    lumen::log::Warning("a patch (" + Fixed(parameters.PatchSize, 1) + " mm at " +
      Fixed(parameters.TexelsPerMm, 1) + " texels/mm) is larger than the " +
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
      " texture: it repeats the texture inside the patch");
  }
  lumen::cli::ProgressPrinter printer("texturing " + input.filename().string());
  lumen::texture::TextureStageResult r;
  try
  {
    r = lumen::texture::ApplyLappedTexture(mesh, dims[0], dims[1],
      options.Alpha.empty() ? nullptr : texture.Get(), parameters, printer.GetProgress(),
      "'" + input.string() + "'");
  }
  catch (const lumen::ParameterError&)
  {
    throw;
  }
  catch (const lumen::CancelledError&)
  {
    throw;
  }
  catch (const lumen::Error& e)
  {
    if (check.NonManifoldEdges == 0)
    {
      throw;
    }
    throw lumen::Error(input.string() + ": " + lumen::mesh::NonManifoldNote(check) + e.what());
  }
  printer.Finish();

  lumen::OutputTransaction transaction(
    output.has_parent_path() ? output.parent_path() : ".", inputs);
  lumen::io::WriteMesh(r.Mesh, transaction.Stage(output.filename().string()));
  std::string textureNote;
  if (!options.Alpha.empty())
  {
    // The texture with its alpha, beside the mesh: what the overlay cells are drawn with.
    const std::string name = output.stem().string() + "-texture.png";
    lumen::io::WriteTexture(texture, transaction.Stage(name));
    textureNote = ", RGBA texture " + transaction.Destination(name).string();
  }
  else if (options.Texture.empty())
  {
    // The default texture goes beside the mesh, so a viewer has the image to show.
    const std::string name = output.stem().string() + "-texture.png";
    lumen::io::WriteTexture(texture, transaction.Stage(name));
    textureNote = ", texture " + transaction.Destination(name).string();
  }
  transaction.Commit();

  std::ostringstream s;
  s << "wrote " << output.string() << textureNote << "\n"
    << "  triangles: " << r.Triangles << " in " << r.Patches << " patches ("
    << r.Mesh->GetNumberOfPoints() << " points with duplicates at patch borders)\n"
    << "  coverage: " << Fixed(100.0 * r.Coverage, 2) << " % of triangles with valid texture "
    << "coordinates; flipped: " << r.Flipped << "; degenerate: " << r.Degenerate << "\n"
    << "  area distortion |s1 s2 - 1|: mean " << Fixed(r.AreaMean, 4) << ", 95th % "
    << Fixed(r.AreaP95, 4) << "\n"
    << "  angle distortion s1/s2 - 1: mean " << Fixed(r.AngleMean, 4) << ", 95th % "
    << Fixed(r.AngleP95, 4) << " (worst patch's 95th %: " << Fixed(r.WorstPatchAngleP95, 4) << ")";
  if (!options.Alpha.empty())
  {
    s << "\n  splotches: " << r.OverlayCells
      << " overlay cells (Layer 1) over the base triangles (Layer 0), blended through the alpha";
  }
  lumen::log::Info(s.str());
}

} // namespace

lumen::cli::Command lumen::cli::AddTextureCommand(CLI::App& parent)
{
  Command command;
  CLI::App* app = parent.add_subcommand("texture",
    "Map a stochastic texture onto a mesh with lapped patches (texture coordinates, PatchId and "
    "distortion arrays in the output), or --generate the tileable mucosa texture");
  auto options = std::make_shared<TextureOptions>(app);
  app->add_option(
    "MESH", options->Input, "Input mesh (.vtp, .vtk, .stl, .obj, .ply, .3ds, .objbin)");
  app
    ->add_option("--out", options->Output,
      "Output mesh (.vtp keeps everything), or the PNG image with --generate")
    ->required();
  app->add_option("--config", options->Config,
    "Parameters JSON: a run.json (its 'texture' section) or the texture's own parameters; flags "
    "win");
  app->add_option("--texture", options->Texture,
    "Texture image (.png, .jpg, .bmp); default: the generated mucosa texture, written beside "
    "--out");
  app->add_option("--alpha", options->Alpha,
    "Greyscale image (.bmp as in the report) of the texture's size: its alpha channel, the "
    "splotch mask; patches then overlap their neighbours as overlay cells (Layer 1) blended "
    "through it");
  auto& flags = options->Flags;
  flags.Add("--texels-per-mm", &TextureStageParameters::TexelsPerMm, "texels_per_mm",
    "Texture resolution on the surface (texels per mm)");
  flags.Add("--patch-size", &TextureStageParameters::PatchSize, "patch_size",
    "Diameter of a patch on the surface (mm)");
  flags.Add("--max-stretch", &TextureStageParameters::MaxStretch, "max_stretch",
    "Largest stretch a patch may reach before it stops growing (>= 1)");
  flags.Add("--seed", &TextureStageParameters::Seed, "seed",
    "Seed of the random patch rotations and of the generated texture");
  app->add_flag("--generate", options->Generate,
    "Write the stochastic, tileable mucosa texture to --out (PNG) instead of mapping a mesh");
  app->add_flag("--splotch", options->Splotch,
    "With --generate: write a grey splotch alpha mask for --alpha instead (opaque over a "
    "--patch-size patch at --texels-per-mm, fading out towards the square's rim)");
  flags.Add("--size", &TextureStageParameters::TextureSize, "texture_size",
    "Width and height of the generated texture (texels): --generate's, or the default texture's "
    "when no --texture is given");
  SetExample(app,
    "lumen texture colon.vtp --out colon-textured.vtp --patch-size 16 --texels-per-mm 24\n"
    "  lumen texture --generate --out mucosa.png --size 512 --seed 7\n"
    "  lumen texture --generate --splotch --out mask.png --size 512\n"
    "  lumen texture colon.vtp --out colon-splotches.vtp --texture mucosa.png --alpha mask.png");
  command.App = app;
  command.Run = [options] { RunTexture(*options); };
  return command;
}
