// lumen info FILE: what a user needs to know about a volume (size, spacing, origin, direction,
// pixel type, value range, non-finite voxels, physical extent) or a mesh (points, cells by type,
// bounds, arrays, texture coordinates, normals), as text or as JSON.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenMeshIO.h"
#include "lumenMeshTopology.h"
#include "lumenParse.h"
#include "lumenVolumeIO.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

namespace
{

struct InfoOptions
{
  std::string Input;
  bool Json = false;
  std::string Spacing;
  std::string Series;
  std::vector<std::string> Points;
  bool Index = false;
};

struct ValueStats
{
  double Min = std::numeric_limits<double>::infinity();
  double Max = -std::numeric_limits<double>::infinity();
  long long NaN = 0;
  long long Inf = 0;
};

template <class T>
void Scan(const T* values, vtkIdType count, ValueStats& stats)
{
  T lo = std::numeric_limits<T>::max();
  T hi = std::numeric_limits<T>::lowest();
  bool any = false;
  for (vtkIdType i = 0; i < count; ++i)
  {
    const T v = values[i];
    if constexpr (std::is_floating_point<T>::value)
    {
      if (std::isnan(v))
      {
        ++stats.NaN;
        continue;
      }
      if (std::isinf(v))
      {
        ++stats.Inf;
        continue;
      }
    }
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
    any = true;
  }
  if (any)
  {
    stats.Min = static_cast<double>(lo);
    stats.Max = static_cast<double>(hi);
  }
}

std::string Number(double v)
{
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string Triple(const std::array<double, 3>& v, const char* separator = ", ")
{
  return Number(v[0]) + separator + Number(v[1]) + separator + Number(v[2]);
}

lumen::Json ArrayList(vtkFieldData* data)
{
  lumen::Json list = lumen::Json::array();
  for (int i = 0; i < data->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* array = data->GetAbstractArray(i);
    list.push_back({ { "name", array->GetName() ? array->GetName() : "" },
      { "components", array->GetNumberOfComponents() }, { "type", array->GetDataTypeAsString() } });
  }
  return list;
}

/// The voxel nearest each point the user gave: both coordinates and the value there.
lumen::Json PointsInfo(vtkImageData* image, const InfoOptions& options)
{
  const lumen::ImageGeometry g = lumen::io::GetGeometry(image);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  lumen::Json list = lumen::Json::array();
  for (const std::string& text : options.Points)
  {
    const Eigen::Vector3d p =
      g.UserPointToPhysical(lumen::ParseTriple(text, "--point"), options.Index);
    const Eigen::Vector3d index = g.PhysicalToIndex(p);
    lumen::Json entry;
    entry["mm"] = { p.x(), p.y(), p.z() };
    entry["index"] = { index.x(), index.y(), index.z() };
    if (!g.ContainsIndex(index) || !scalars)
    {
      entry["value"] = nullptr;
      entry["inside"] = false;
    }
    else
    {
      int ijk[3];
      for (int i = 0; i < 3; ++i)
      {
        ijk[i] = std::clamp(static_cast<int>(std::lround(index[i])), 0, g.Size[i] - 1);
      }
      const vtkIdType id = image->ComputePointId(ijk);
      lumen::Json value = lumen::Json::array();
      for (int c = 0; c < scalars->GetNumberOfComponents(); ++c)
      {
        value.push_back(scalars->GetComponent(id, c));
      }
      entry["voxel"] = ijk;
      entry["value"] = value.size() == 1 ? value[0] : value;
      entry["inside"] = true;
    }
    list.push_back(entry);
  }
  return list;
}

lumen::Json VolumeInfo(vtkImageData* image)
{
  const lumen::ImageGeometry g = lumen::io::GetGeometry(image);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  ValueStats stats;
  if (scalars)
  {
    void* pointer = scalars->GetVoidPointer(0);
    const vtkIdType count = scalars->GetNumberOfValues();
    switch (scalars->GetDataType())
    {
      vtkTemplateMacro(Scan(static_cast<const VTK_TT*>(pointer), count, stats));
    }
  }
  // The box of the voxel centres in physical space (the corners under the direction matrix).
  std::array<double, 3> lo{ 1e300, 1e300, 1e300 };
  std::array<double, 3> hi{ -1e300, -1e300, -1e300 };
  for (int corner = 0; corner < 8; ++corner)
  {
    const Eigen::Vector3d index((corner & 1) ? g.Size[0] - 1 : 0, (corner & 2) ? g.Size[1] - 1 : 0,
      (corner & 4) ? g.Size[2] - 1 : 0);
    const Eigen::Vector3d p = g.IndexToPhysical(index);
    for (int i = 0; i < 3; ++i)
    {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  lumen::Json info;
  info["kind"] = "volume";
  info["size"] = g.Size;
  info["spacing"] = g.Spacing;
  info["origin"] = g.Origin;
  info["direction"] = g.Direction;
  info["pixel_type"] = scalars ? scalars->GetDataTypeAsString() : "none";
  info["components"] = scalars ? scalars->GetNumberOfComponents() : 0;
  info["voxels"] = g.NumberOfVoxels();
  if (std::isfinite(stats.Min))
  {
    info["range"] = { stats.Min, stats.Max };
  }
  else
  {
    info["range"] = nullptr;
  }
  info["nan_voxels"] = stats.NaN;
  info["inf_voxels"] = stats.Inf;
  info["extent_min"] = lo;
  info["extent_max"] = hi;
  return info;
}

lumen::Json MeshInfo(vtkPolyData* mesh)
{
  long long triangles = 0;
  long long quads = 0;
  long long otherPolygons = 0;
  vtkCellArray* polys = mesh->GetPolys();
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    const vtkIdType n = polys->GetCellSize(c);
    triangles += n == 3;
    quads += n == 4;
    otherPolygons += n != 3 && n != 4;
  }
  double b[6];
  mesh->GetBounds(b);
  lumen::Json info;
  info["kind"] = "mesh";
  info["points"] = mesh->GetNumberOfPoints();
  info["cells"] = mesh->GetNumberOfCells();
  info["cell_types"] = { { "vertices", mesh->GetNumberOfVerts() },
    { "lines", mesh->GetNumberOfLines() }, { "triangles", triangles }, { "quads", quads },
    { "other_polygons", otherPolygons }, { "strips", mesh->GetNumberOfStrips() } };
  info["bounds_min"] = { b[0], b[2], b[4] };
  info["bounds_max"] = { b[1], b[3], b[5] };
  info["point_arrays"] = ArrayList(mesh->GetPointData());
  info["cell_arrays"] = ArrayList(mesh->GetCellData());
  info["texture_coordinates"] = mesh->GetPointData()->GetTCoords() != nullptr;
  info["normals"] = mesh->GetPointData()->GetNormals() != nullptr;
  return info;
}

std::string ArraysText(const lumen::Json& arrays)
{
  if (arrays.empty())
  {
    return "none";
  }
  std::string text;
  for (const auto& a : arrays)
  {
    text += (text.empty() ? "" : ", ") + a["name"].get<std::string>() + " (" +
      std::to_string(a["components"].get<int>()) + " x " + a["type"].get<std::string>() + ")";
  }
  return text;
}

void PrintText(const lumen::Json& info)
{
  auto line = [](const std::string& key, const std::string& value)
  { std::cout << std::left << std::setw(14) << (key + ":") << value << "\n"; };
  line("file", info["file"].get<std::string>());
  line("kind", info["kind"].get<std::string>());
  if (info["kind"] == "volume")
  {
    const auto size = info["size"].get<std::array<int, 3>>();
    line("size",
      std::to_string(size[0]) + " x " + std::to_string(size[1]) + " x " + std::to_string(size[2]) +
        " voxels");
    line("spacing", Triple(info["spacing"].get<std::array<double, 3>>(), " x ") + " mm");
    line("origin", Triple(info["origin"].get<std::array<double, 3>>()) + " mm");
    const auto d = info["direction"].get<std::array<double, 9>>();
    line("direction",
      "[" + Triple({ d[0], d[1], d[2] }, " ") + "; " + Triple({ d[3], d[4], d[5] }, " ") + "; " +
        Triple({ d[6], d[7], d[8] }, " ") + "]");
    const int components = info["components"].get<int>();
    line("pixel type",
      info["pixel_type"].get<std::string>() + ", " + std::to_string(components) +
        (components == 1 ? " component" : " components"));
    line("value range",
      info["range"].is_null()
        ? std::string("none (no finite voxel)")
        : Number(info["range"][0].get<double>()) + " .. " + Number(info["range"][1].get<double>()));
    if (info["nan_voxels"].get<long long>() > 0 || info["inf_voxels"].get<long long>() > 0)
    {
      line("non-finite",
        std::to_string(info["nan_voxels"].get<long long>()) + " NaN, " +
          std::to_string(info["inf_voxels"].get<long long>()) + " Inf voxels");
    }
    const auto lo = info["extent_min"].get<std::array<double, 3>>();
    const auto hi = info["extent_max"].get<std::array<double, 3>>();
    line("extent",
      "x " + Number(lo[0]) + " .. " + Number(hi[0]) + ", y " + Number(lo[1]) + " .. " +
        Number(hi[1]) + ", z " + Number(lo[2]) + " .. " + Number(hi[2]) + " mm (voxel centres)");
    if (info.contains("points"))
    {
      for (const auto& point : info["points"])
      {
        const auto mm = point["mm"].get<std::array<double, 3>>();
        const auto index = point["index"].get<std::array<double, 3>>();
        line("point",
          Triple(mm) + " mm = index " + Triple(index) + ": " +
            (point["inside"].get<bool>() ? "value " + point["value"].dump() : "outside the image"));
      }
    }
    return;
  }
  line("points", std::to_string(info["points"].get<long long>()));
  const auto& t = info["cell_types"];
  std::string cells = std::to_string(info["cells"].get<long long>()) + " (";
  bool first = true;
  for (const char* key : { "triangles", "quads", "other_polygons", "strips", "lines", "vertices" })
  {
    if (t[key].get<long long>() > 0)
    {
      cells += (first ? "" : ", ") + std::to_string(t[key].get<long long>()) + " " + key;
      first = false;
    }
  }
  line("cells", cells + ")");
  const auto lo = info["bounds_min"].get<std::array<double, 3>>();
  const auto hi = info["bounds_max"].get<std::array<double, 3>>();
  line("bounds",
    "x " + Number(lo[0]) + " .. " + Number(hi[0]) + ", y " + Number(lo[1]) + " .. " +
      Number(hi[1]) + ", z " + Number(lo[2]) + " .. " + Number(hi[2]) + " mm");
  line("point arrays", ArraysText(info["point_arrays"]));
  line("cell arrays", ArraysText(info["cell_arrays"]));
  line("tcoords", info["texture_coordinates"].get<bool>() ? "yes" : "no");
  line("normals", info["normals"].get<bool>() ? "yes" : "no");
}

void RunInfo(const InfoOptions& options)
{
  const std::filesystem::path input = options.Input;
  lumen::Json info;
  for (const std::string& text : options.Points)
  {
    lumen::ParseTriple(text, "--point"); // before reading: a typo must not cost a DICOM load
  }
  const bool mesh = lumen::io::IsMeshPath(input);
  if (mesh && !options.Points.empty())
  {
    throw lumen::ParameterError(
      "--point: '" + input.string() + "' is a mesh; --point needs a volume");
  }
  if (mesh)
  {
    vtkSmartPointer<vtkPolyData> read = lumen::io::ReadMesh(input);
    lumen::mesh::CheckTopology(read, input.string());
    info = MeshInfo(read);
  }
  else
  {
    lumen::io::VolumeReadOptions read;
    if (!options.Spacing.empty())
    {
      read.StackSpacing = lumen::ParseTriple(options.Spacing, "--spacing");
    }
    read.SeriesUid = options.Series;
    if (!std::filesystem::exists(input))
    {
      throw lumen::Error("cannot read '" + input.string() + "': no such file or folder");
    }
    if (!lumen::io::IsVolumePath(input))
    {
      throw lumen::Error("cannot read '" + input.string() + "': unknown extension '" +
        input.extension().string() +
        "' (volumes: a DICOM or slice folder, .nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, .png, "
        ".jpg, .bmp, .tif; meshes: .vtp, .vtk, .stl, .obj, .ply, .3ds, .objbin)");
    }
    lumen::cli::ProgressPrinter printer("reading " + input.filename().string());
    auto volume = lumen::io::ReadVolume(input, read, printer.GetProgress());
    printer.Finish();
    info = VolumeInfo(volume);
    if (!options.Points.empty())
    {
      info["points"] = PointsInfo(volume, options);
    }
  }

  info["file"] = input.string();
  if (options.Json)
  {
    std::cout << info.dump(2) << std::endl;
  }
  else
  {
    PrintText(info);
    std::cout << std::flush;
  }
}

} // namespace

lumen::cli::Command lumen::cli::AddInfoCommand(CLI::App& parent)
{
  auto options = std::make_shared<InfoOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand("info",
    "Describe a volume (size, spacing, origin, direction, type, value range) or a mesh "
    "(points, cells, bounds, arrays, texture coordinates)");
  app
    ->add_option(
      "FILE", options->Input, "Volume file, DICOM folder, folder of 2D slices, or mesh file")
    ->required();
  app->add_flag("--json", options->Json, "Print the same information as JSON");
  app->add_option("--spacing", options->Spacing,
    "Spacing sx,sy,sz (mm) of a folder of 2D slices (required for one)");
  app->add_option("--series", options->Series,
    "SeriesInstanceUID to read from a DICOM folder with several series");
  app->add_option("--point", options->Points,
    "Print the voxel value at x,y,z (mm; voxel index with --index); repeatable");
  app->add_flag("--index", options->Index, "--point values are voxel indices, not mm");
  SetExample(app, "lumen info lumen-out/volume.nrrd --point 120,64,100 --index");
  command.App = app;
  command.Run = [options] { RunInfo(*options); };
  return command;
}
