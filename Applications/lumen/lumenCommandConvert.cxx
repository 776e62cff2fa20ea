// lumen convert IN OUT: volume -> volume or mesh -> mesh, chosen by the extensions. The output is
// checked (known extension, not the input) before anything is read, and written atomically.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenMeshIO.h"
#include "lumenMeshTopology.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cctype>

namespace
{

struct ConvertOptions
{
  std::string Input;
  std::string Output;
  std::string Spacing;
  std::string Origin;
  std::string Series;
};

std::string LowerName(const std::filesystem::path& path)
{
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name;
}

bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
    s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Extensions WriteVolume writes.
bool IsWritableVolume(const std::filesystem::path& path)
{
  const std::string name = LowerName(path);
  for (const char* ext : { ".nrrd", ".nhdr", ".mha", ".mhd", ".nii", ".nii.gz" })
  {
    if (EndsWith(name, ext))
    {
      return true;
    }
  }
  return false;
}

/// Extensions WriteMesh writes (3DS is import only).
bool IsWritableMesh(const std::filesystem::path& path)
{
  return lumen::io::IsMeshPath(path) && !EndsWith(LowerName(path), ".3ds");
}

void RunConvert(const ConvertOptions& options)
{
  const std::filesystem::path input = options.Input;
  const std::filesystem::path output = options.Output;
  lumen::CheckOutputNotInput(output, { input }, "OUT");
  if (!std::filesystem::exists(input))
  {
    throw lumen::Error("cannot read '" + input.string() + "': no such file or folder");
  }
  const bool meshIn = lumen::io::IsMeshPath(input) && !std::filesystem::is_directory(input);
  if (meshIn)
  {
    if (IsWritableVolume(output))
    {
      throw lumen::Error("cannot convert the mesh '" + input.string() + "' into the volume '" +
        output.string() + "'; write a mesh (.vtp, .vtk, .stl, .obj, .ply, .objbin)");
    }
    if (!IsWritableMesh(output))
    {
      throw lumen::Error("cannot write '" + output.string() + "': unknown mesh extension '" +
        output.extension().string() + "' (write .vtp, .vtk, .stl, .obj, .ply or .objbin)");
    }
    if (!options.Spacing.empty() || !options.Origin.empty() || !options.Series.empty())
    {
      throw lumen::ParameterError(
        "--spacing, --origin and --series apply to volumes, not to the mesh '" + input.string() +
        "'");
    }
    auto mesh = lumen::io::ReadMesh(input);
    lumen::mesh::CheckTopology(mesh, input.string());
    lumen::io::WriteMesh(mesh, output);
    lumen::log::Info("wrote " + output.string() + " (" + std::to_string(mesh->GetNumberOfPoints()) +
      " points, " + std::to_string(mesh->GetNumberOfCells()) + " cells)");
    return;
  }
  if (!lumen::io::IsVolumePath(input))
  {
    throw lumen::Error("cannot read '" + input.string() + "': unknown extension '" +
      input.extension().string() +
      "' (volumes: a DICOM or slice folder, .nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, .png, "
      ".jpg, .bmp, .tif; meshes: .vtp, .vtk, .stl, .obj, .ply, .3ds, .objbin)");
  }
  if (IsWritableMesh(output))
  {
    throw lumen::Error("cannot convert the volume '" + input.string() + "' into the mesh '" +
      output.string() + "': a surface has to be extracted first; 'lumen surface' does that");
  }
  if (!IsWritableVolume(output))
  {
    throw lumen::Error("cannot write '" + output.string() + "': unknown volume extension '" +
      output.extension().string() + "' (write .nrrd, .nhdr, .mha, .mhd, .nii or .nii.gz)");
  }
  lumen::io::VolumeReadOptions read;
  if (!options.Spacing.empty())
  {
    read.StackSpacing = lumen::ParseTriple(options.Spacing, "--spacing");
  }
  if (!options.Origin.empty())
  {
    read.StackOrigin = lumen::ParseTriple(options.Origin, "--origin");
  }
  read.SeriesUid = options.Series;
  lumen::cli::ProgressPrinter printer("reading " + input.filename().string());
  auto volume = lumen::io::ReadVolume(input, read, printer.GetProgress());
  printer.Finish();
  lumen::io::WriteVolume(volume, output);
  const lumen::ImageGeometry g = lumen::io::GetGeometry(volume);
  lumen::log::Info("wrote " + output.string() + " (" + std::to_string(g.Size[0]) + " x " +
    std::to_string(g.Size[1]) + " x " + std::to_string(g.Size[2]) + " voxels)");
}

} // namespace

lumen::cli::Command lumen::cli::AddConvertCommand(CLI::App& parent)
{
  auto options = std::make_shared<ConvertOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("convert",
    "Convert a volume (DICOM folder, slice folder, NRRD, MetaImage, NIfTI) to another volume "
    "format, or a mesh (VTP, VTK, STL, OBJ, PLY, 3DS, ObjBIN) to another mesh format");
  app->add_option("IN", options->Input, "Input volume, DICOM folder, slice folder or mesh")
    ->required();
  app
    ->add_option(
      "OUT", options->Output, "Output file; its extension chooses the format (never the input)")
    ->required();
  app->add_option("--spacing", options->Spacing,
    "Spacing sx,sy,sz (mm) of a folder of 2D slices (required for one)");
  app->add_option("--origin", options->Origin, "Origin x,y,z (mm) of a folder of 2D slices");
  app->add_option("--series", options->Series,
    "SeriesInstanceUID to read from a DICOM folder with several series");
  SetExample(app, "lumen convert chest-ct-dicom/ chest-ct.nrrd");
  command.App = app;
  command.Run = [options] { RunConvert(*options); };
  return command;
}
