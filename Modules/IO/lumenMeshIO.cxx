// Mesh reading and writing through VTK's readers and writers. VTK reports a damaged file with
// vtkErrorMacro and an empty output rather than an exception, so every reader runs under a
// VTKErrorCapture and its output is checked; either failure becomes one lumen::Error naming the
// file, and VTK's own text never reaches the console.
#include "lumenMeshIO.h"

#include "lumen3DSCheck.h"
#include "lumenError.h"
#include "lumenJson.h"
#include "lumenLog.h"
#include "lumenObjBin.h"
#include "lumenOutput.h"
#include "lumenVTKErrorCapture.h"

#include <vtk3DSImporter.h>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkAlgorithm.h>
#include <vtkAppendPolyData.h>
#include <vtkAutoInit.h>
#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkMapper.h>
#include <vtkMatrix4x4.h>
#include <vtkOBJReader.h>
#include <vtkOBJWriter.h>
#include <vtkObjectFactory.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkPolyDataReader.h>
#include <vtkPolyDataWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

// vtk3DSImporter builds mappers and actors, which only the OpenGL2 module's factories provide.
VTK_MODULE_INIT(vtkRenderingOpenGL2);

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace detail
{

vtkStandardNewMacro(vtkLumenCaptureWindow);

VTKErrorCapture::VTKErrorCapture()
  : Previous(vtkOutputWindow::GetInstance())
  , PreviousVerbosity(vtkLogger::GetCurrentVerbosityCutoff())
{
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  vtkOutputWindow::SetInstance(this->Window);
  this->Observer->SetClientData(this);
  this->Observer->SetCallback([](vtkObject*, unsigned long, void* clientData, void*)
    { ++static_cast<VTKErrorCapture*>(clientData)->EventErrors; });
}

VTKErrorCapture::~VTKErrorCapture()
{
  vtkOutputWindow::SetInstance(this->Previous);
  vtkLogger::SetStderrVerbosity(this->PreviousVerbosity);
}

void VTKErrorCapture::Watch(vtkObject* object)
{
  object->AddObserver(vtkCommand::ErrorEvent, this->Observer);
}

} // namespace detail

namespace
{

std::string Extension(const fs::path& path)
{
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool IsObjBin(const std::string& ext)
{
  return ext == ".objbin" || ext == ".bin";
}

const char* FormatName(const std::string& ext)
{
  if (ext == ".vtp")
  {
    return "VTK XML PolyData";
  }
  if (ext == ".vtk")
  {
    return "legacy VTK polydata";
  }
  if (ext == ".stl")
  {
    return "STL";
  }
  if (ext == ".obj")
  {
    return "OBJ";
  }
  if (ext == ".ply")
  {
    return "PLY";
  }
  if (ext == ".3ds")
  {
    return "3DS";
  }
  return "ObjBIN";
}

[[noreturn]] void ThrowDamaged(const fs::path& path, const std::string& ext)
{
  throw Error("cannot read " + Quoted(path) + ": not a valid " + FormatName(ext) +
    " file (damaged, truncated or another format)");
}

/// Runs a VTK polydata reader and checks what it gave.
vtkSmartPointer<vtkPolyData> RunReader(vtkAlgorithm* reader, const fs::path& path,
  const std::string& ext, detail::VTKErrorCapture& capture)
{
  capture.Watch(reader);
  reader->Update();
  auto* output = vtkPolyData::SafeDownCast(reader->GetOutputDataObject(0));
  if (capture.HasError() || !output)
  {
    ThrowDamaged(path, ext);
  }
  vtkSmartPointer<vtkPolyData> mesh = output;
  return mesh;
}

/// Imports a 3DS scene: every actor's polydata, moved by the actor's matrix, appended into one.
vtkSmartPointer<vtkPolyData> Read3DS(
  const fs::path& path, const std::string& ext, detail::VTKErrorCapture& capture)
{
  detail::Check3DS(path);
  vtkNew<vtk3DSImporter> importer;
  capture.Watch(importer);
  importer->SetFileName(path.string().c_str());
  importer->ComputeNormalsOff();
  vtkNew<vtkRenderWindow> window;
  importer->SetRenderWindow(window);
  importer->Read();
  // The 3DS parser reads one chunk header past the end of every chunk list (and so past the end
  // of the file); a damaged file shows as no usable mesh instead.
  vtkRenderer* renderer = importer->GetRenderer();
  if (!renderer)
  {
    ThrowDamaged(path, ext);
  }
  vtkNew<vtkAppendPolyData> append;
  vtkActorCollection* actors = renderer->GetActors();
  actors->InitTraversal();
  int pieces = 0;
  while (vtkActor* actor = actors->GetNextActor())
  {
    vtkMapper* mapper = actor->GetMapper();
    vtkAlgorithm* source = mapper ? mapper->GetInputAlgorithm() : nullptr;
    if (!source)
    {
      continue;
    }
    source->Update();
    auto* piece = vtkPolyData::SafeDownCast(source->GetOutputDataObject(0));
    if (!piece || piece->GetNumberOfPoints() == 0)
    {
      continue;
    }
    vtkNew<vtkTransform> transform;
    transform->SetMatrix(actor->GetMatrix());
    vtkNew<vtkTransformPolyDataFilter> move;
    move->SetInputData(piece);
    move->SetTransform(transform);
    move->Update();
    append->AddInputData(move->GetOutput());
    ++pieces;
  }
  if (pieces == 0)
  {
    ThrowDamaged(path, ext);
  }
  // The importer hands over triangle strips; Lumen's meshes are triangles.
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(append->GetOutputPort());
  triangles->Update();
  vtkSmartPointer<vtkPolyData> mesh = triangles->GetOutput();
  return mesh;
}

/// A binary STL (80-byte header, uint32 count, 50 bytes per triangle) cut short is read by VTK
/// as a smaller mesh without complaint; its length is checked here. ASCII STL starts "solid".
void CheckBinarySTLLength(const fs::path& path)
{
  std::ifstream stream(path, std::ios::binary);
  char header[84] = {};
  stream.read(header, sizeof(header));
  const std::streamsize got = stream.gcount();
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (got >= 5 && std::string(header, 5) == "solid")
  {
    // An ASCII file, unless its length is exactly that of a binary one (some binary headers
    // start with "solid" too).
    if (got < 84)
    {
      return;
    }
  }
  if (got < 84)
  {
    throw Error("cannot read " + Quoted(path) + ": not a valid STL file (" + std::to_string(size) +
      " bytes, shorter than a binary STL header)");
  }
  const auto* count = reinterpret_cast<const unsigned char*>(header + 80);
  const std::uint64_t triangles = static_cast<std::uint64_t>(count[0]) |
    (static_cast<std::uint64_t>(count[1]) << 8) | (static_cast<std::uint64_t>(count[2]) << 16) |
    (static_cast<std::uint64_t>(count[3]) << 24);
  const std::uint64_t expected = 84 + 50 * triangles;
  const bool ascii = std::string(header, 5) == "solid";
  if (size == expected || ascii)
  {
    return;
  }
  if (size < expected)
  {
    throw Error("cannot read " + Quoted(path) + ": truncated binary STL file (" +
      std::to_string(triangles) + " triangles need " + std::to_string(expected) +
      " bytes; it has " + std::to_string(size) + ")");
  }
}

[[noreturn]] void PlyDamaged(const fs::path& path, const std::string& why)
{
  throw Error("cannot read " + Quoted(path) + ": not a valid PLY file (" + why + ")");
}

struct PlyProperty
{
  int Size = 0;      // bytes of a scalar, or of a list's items
  int CountSize = 0; // bytes of a list's count; 0 for a scalar
};

struct PlyElement
{
  std::uint64_t Count = 0;
  std::vector<PlyProperty> Properties;
};

struct PlyHeader
{
  std::string Format;
  std::vector<PlyElement> Elements;
};

int PlyTypeSize(const fs::path& path, const std::string& type)
{
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
  {
    return 1;
  }
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
  {
    return 2;
  }
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
    type == "float32")
  {
    return 4;
  }
  if (type == "double" || type == "float64")
  {
    return 8;
  }
  PlyDamaged(path, "unknown property type '" + Excerpt(type) + "'");
}

/// The header's format and elements, the stream left at the first byte of the data.
PlyHeader ReadPlyHeader(const fs::path& path, std::istream& stream)
{
  std::string line;
  if (!std::getline(stream, line) || (line != "ply" && line != "ply\r"))
  {
    PlyDamaged(path, "no 'ply' magic line");
  }
  PlyHeader header;
  while (std::getline(stream, line))
  {
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format")
    {
      words >> header.Format;
    }
    else if (keyword == "element")
    {
      std::string name;
      PlyElement element;
      if (!(words >> name >> element.Count))
      {
        PlyDamaged(path, "bad element line '" + Excerpt(line, 64) + "'");
      }
      header.Elements.push_back(element);
    }
    else if (keyword == "property")
    {
      if (header.Elements.empty())
      {
        PlyDamaged(path, "property before any element");
      }
      std::string type;
      words >> type;
      PlyProperty property;
      if (type == "list")
      {
        std::string countType;
        std::string itemType;
        words >> countType >> itemType;
        property.CountSize = PlyTypeSize(path, countType);
        property.Size = PlyTypeSize(path, itemType);
      }
      else
      {
        property.Size = PlyTypeSize(path, type);
      }
      header.Elements.back().Properties.push_back(property);
    }
    else if (keyword == "end_header")
    {
      return header;
    }
  }
  PlyDamaged(path, "no end_header");
}

void CheckPlyAsciiData(const fs::path& path, std::istream& stream, const PlyHeader& header)
{
  std::string token;
  for (const PlyElement& element : header.Elements)
  {
    for (std::uint64_t i = 0; i < element.Count && !element.Properties.empty(); ++i)
    {
      for (const PlyProperty& property : element.Properties)
      {
        if (!(stream >> token))
        {
          PlyDamaged(path, "truncated");
        }
        const long long items = property.CountSize > 0 ? std::atoll(token.c_str()) : 0;
        for (long long k = 0; k < items; ++k)
        {
          if (!(stream >> token))
          {
            PlyDamaged(path, "truncated");
          }
        }
      }
    }
  }
}

void CheckPlyBinaryData(const fs::path& path, std::istream& stream, const PlyHeader& header)
{
  const bool little = header.Format == "binary_little_endian";
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  std::uint64_t offset = static_cast<std::uint64_t>(stream.tellg());
  for (const PlyElement& element : header.Elements)
  {
    for (std::uint64_t i = 0; i < element.Count && !element.Properties.empty(); ++i)
    {
      for (const PlyProperty& property : element.Properties)
      {
        if (property.CountSize == 0)
        {
          offset += static_cast<std::uint64_t>(property.Size);
          continue;
        }
        unsigned char count[4] = {};
        stream.seekg(static_cast<std::streamoff>(offset));
        if (offset + property.CountSize > size ||
          !stream.read(reinterpret_cast<char*>(count), property.CountSize))
        {
          PlyDamaged(path, "truncated");
        }
        std::uint64_t items = 0;
        for (int b = 0; b < property.CountSize; ++b)
        {
          const int at = little ? property.CountSize - 1 - b : b;
          items = (items << 8) | count[at];
        }
        offset += static_cast<std::uint64_t>(property.CountSize) + items * property.Size;
      }
      if (offset > size)
      {
        PlyDamaged(path, "truncated");
      }
    }
  }
}

/// VTK's PLY reader can crash on a damaged file, so the file is walked first: the header's
/// elements and properties must account for the data, ASCII or binary, without running past
/// the end. Nothing is allocated for the counts.
void CheckPLY(const fs::path& path)
{
  std::ifstream stream(path, std::ios::binary);
  const PlyHeader header = ReadPlyHeader(path, stream);
  if (header.Format == "ascii")
  {
    CheckPlyAsciiData(path, stream, header);
  }
  else if (header.Format == "binary_little_endian" || header.Format == "binary_big_endian")
  {
    CheckPlyBinaryData(path, stream, header);
  }
  else
  {
    PlyDamaged(path, "unknown format '" + Excerpt(header.Format) + "'");
  }
}

} // namespace

vtkSmartPointer<vtkPolyData> TrianglesForWriting(
  vtkPolyData* mesh, const std::string& name, const std::string& format)
{
  bool onlyTriangles = mesh->GetNumberOfStrips() == 0 && mesh->GetNumberOfVerts() == 0 &&
    mesh->GetNumberOfLines() == 0;
  if (onlyTriangles)
  {
    vtkCellArray* polys = mesh->GetPolys();
    onlyTriangles = polys->IsHomogeneous() == 3 || polys->GetNumberOfCells() == 0;
  }
  vtkSmartPointer<vtkPolyData> result = mesh;
  if (!onlyTriangles)
  {
    if (mesh->GetNumberOfVerts() + mesh->GetNumberOfLines() > 0)
    {
      log::Warning("writing '" + name + "': " + format + " holds triangles only; " +
        std::to_string(mesh->GetNumberOfVerts() + mesh->GetNumberOfLines()) +
        " vertex and line cells are left out");
    }
    vtkNew<vtkTriangleFilter> triangulate;
    triangulate->SetInputData(mesh);
    triangulate->PassVertsOff();
    triangulate->PassLinesOff();
    triangulate->Update();
    result = triangulate->GetOutput();
  }
  if (result->GetNumberOfPolys() == 0)
  {
    throw Error("cannot write '" + name + "': the mesh has no triangles (" + format +
      " holds triangles only)");
  }
  return result;
}

namespace
{
/// True when no point is a corner of two polygons: every triangle stores its corners on its own,
/// as STL does and as some OBJ/PLY/VTK exporters do.
bool IsTriangleSoup(vtkPolyData* mesh)
{
  if (mesh->GetNumberOfPolys() < 2)
  {
    return false;
  }
  std::vector<unsigned char> used(static_cast<size_t>(mesh->GetNumberOfPoints()), 0);
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  vtkCellArray* polys = mesh->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (used[ids[i]])
      {
        return false;
      }
      used[ids[i]] = 1;
    }
  }
  return true;
}

/// The mesh with its coincident points merged (within 1e-6 of its bounding box's diagonal: a
/// float32 STL's rounding, far below any voxel) and its polygons wound consistently, with
/// point normals. Without this an STL surface is one hole per triangle edge and the
/// path finds no closed section. The winding follows the first triangle's (as written), so a
/// mesh read from STL gives the same path as from the VTP it was written from. Says how many
/// points were merged. vtkCleanPolyData, not its threaded static peer: with a tolerance the
/// latter's merge depends on the threads' order (a run in ten left a few PLY points unmerged).
vtkSmartPointer<vtkPolyData> MergeCoincidentPoints(vtkPolyData* mesh, const fs::path& path)
{
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputData(mesh);
  clean->ToleranceIsAbsoluteOff();
  clean->SetTolerance(1e-6);
  clean->ConvertLinesToPointsOff();
  clean->ConvertPolysToLinesOff();
  clean->ConvertStripsToPolysOff();
  clean->Update();
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputConnection(clean->GetOutputPort());
  normals->ConsistencyOn();
  normals->SplittingOff();
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  normals->Update();
  vtkSmartPointer<vtkPolyData> merged = normals->GetOutput();
  const vtkIdType removed = mesh->GetNumberOfPoints() - merged->GetNumberOfPoints();
  log::Info("read " + path.filename().string() + ": merged " + std::to_string(removed) +
    " coincident points (" + std::to_string(merged->GetNumberOfPoints()) + " left)");
  return merged;
}
/// VTK's OBJ and PLY writers ignore a failed write (a full disk, a file size limit) and
/// report success, so what they wrote is read back: a whole PLY file walks to its end, a whole
/// OBJ file holds every point and polygon.
bool WrittenWhole(vtkPolyData* mesh, const std::string& staged, const std::string& ext)
{
  if (ext == ".ply")
  {
    try
    {
      CheckPLY(staged);
    }
    catch (const Error&)
    {
      return false;
    }
    return true;
  }
  if (ext != ".obj")
  {
    return true;
  }
  detail::VTKErrorCapture capture;
  vtkNew<vtkOBJReader> reader;
  capture.Watch(reader);
  reader->SetFileName(staged.c_str());
  reader->Update();
  vtkPolyData* back = reader->GetOutput();
  return !capture.HasError() && back->GetNumberOfPoints() == mesh->GetNumberOfPoints() &&
    back->GetNumberOfPolys() + back->GetNumberOfStrips() >=
    mesh->GetNumberOfPolys() + mesh->GetNumberOfStrips();
}

} // namespace

bool IsMeshPath(const fs::path& path)
{
  const std::string ext = Extension(path);
  return ext == ".vtp" || ext == ".vtk" || ext == ".stl" || ext == ".obj" || ext == ".ply" ||
    ext == ".3ds" || IsObjBin(ext);
}

vtkSmartPointer<vtkPolyData> ReadMesh(const fs::path& path)
{
  std::error_code ec;
  if (!fs::exists(path, ec))
  {
    throw Error("cannot read " + Quoted(path) + ": no such file");
  }
  if (fs::is_directory(path, ec))
  {
    throw Error("cannot read " + Quoted(path) + ": it is a folder, not a mesh file");
  }
  const std::string ext = Extension(path);
  if (!IsMeshPath(path))
  {
    throw Error("cannot read " + Quoted(path) + ": unknown mesh extension '" + ext +
      "' (meshes: .vtp, .vtk, .stl, .obj, .ply, .3ds, .objbin)");
  }
  if (IsObjBin(ext))
  {
    return ReadObjBin(path);
  }
  const std::string name = path.string();
  detail::VTKErrorCapture capture;
  vtkSmartPointer<vtkPolyData> mesh;
  if (ext == ".vtp")
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    if (!reader->CanReadFile(name.c_str()))
    {
      ThrowDamaged(path, ext);
    }
    reader->SetFileName(name.c_str());
    mesh = RunReader(reader, path, ext, capture);
  }
  else if (ext == ".vtk")
  {
    vtkNew<vtkPolyDataReader> reader;
    reader->SetFileName(name.c_str());
    if (!reader->IsFilePolyData())
    {
      throw Error("cannot read " + Quoted(path) +
        ": not a legacy VTK polydata file (damaged, truncated, or another dataset type)");
    }
    mesh = RunReader(reader, path, ext, capture);
  }
  else if (ext == ".stl")
  {
    CheckBinarySTLLength(path);
    vtkNew<vtkSTLReader> reader;
    reader->SetFileName(name.c_str());
    reader->MergingOff(); // merged below, with a tolerance, like any triangle soup
    mesh = RunReader(reader, path, ext, capture);
  }
  else if (ext == ".obj")
  {
    vtkNew<vtkOBJReader> reader;
    reader->SetFileName(name.c_str());
    mesh = RunReader(reader, path, ext, capture);
  }
  else if (ext == ".ply")
  {
    CheckPLY(path);
    vtkNew<vtkPLYReader> reader;
    if (!reader->CanReadFile(name.c_str()))
    {
      ThrowDamaged(path, ext);
    }
    reader->SetFileName(name.c_str());
    mesh = RunReader(reader, path, ext, capture);
  }
  else
  {
    mesh = Read3DS(path, ext, capture);
  }
  if (mesh->GetNumberOfPoints() == 0 || mesh->GetNumberOfCells() == 0)
  {
    throw Error("cannot read " + Quoted(path) + ": no mesh in it (" +
      std::to_string(mesh->GetNumberOfPoints()) + " points, " +
      std::to_string(mesh->GetNumberOfCells()) + " cells; damaged, truncated or empty " +
      FormatName(ext) + " file)");
  }
  // A textured soup keeps its corners apart: its texture seams live there.
  if (ext == ".stl" ||
    (ext != ".3ds" && mesh->GetPointData()->GetTCoords() == nullptr && IsTriangleSoup(mesh)))
  {
    mesh = MergeCoincidentPoints(mesh, path);
  }
  return mesh;
}

void WriteMesh(vtkPolyData* mesh, const fs::path& path)
{
  const std::string ext = Extension(path);
  if (!IsMeshPath(path) || ext == ".3ds")
  {
    throw Error("cannot write " + Quoted(path) + ": unknown mesh extension '" + ext +
      "' (write .vtp, .vtk, .stl, .obj, .ply or .objbin)");
  }
  if (!mesh || mesh->GetNumberOfPoints() == 0)
  {
    throw Error("cannot write " + Quoted(path) + ": the mesh is empty");
  }
  if (IsObjBin(ext))
  {
    WriteObjBin(mesh, path);
    return;
  }
  OutputTransaction output(path.parent_path());
  const std::string staged = output.Stage(path.filename().string()).string();
  detail::VTKErrorCapture capture;
  int ok = 0;
  if (ext == ".vtp")
  {
    vtkNew<vtkXMLPolyDataWriter> writer;
    capture.Watch(writer);
    writer->SetInputData(mesh);
    writer->SetFileName(staged.c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
    ok = writer->Write();
  }
  else if (ext == ".vtk")
  {
    vtkNew<vtkPolyDataWriter> writer;
    capture.Watch(writer);
    writer->SetInputData(mesh);
    writer->SetFileName(staged.c_str());
    writer->SetFileTypeToBinary();
    ok = writer->Write();
  }
  else if (ext == ".stl")
  {
    vtkSmartPointer<vtkPolyData> triangles = TrianglesForWriting(mesh, path.string(), "the format");
    vtkNew<vtkSTLWriter> writer;
    capture.Watch(writer);
    writer->SetInputData(triangles);
    writer->SetFileName(staged.c_str());
    writer->SetFileTypeToBinary();
    ok = writer->Write();
  }
  else if (ext == ".obj")
  {
    vtkNew<vtkOBJWriter> writer;
    capture.Watch(writer);
    writer->SetInputData(mesh);
    writer->SetFileName(staged.c_str());
    ok = writer->Write();
  }
  else
  {
    vtkNew<vtkPLYWriter> writer;
    capture.Watch(writer);
    writer->SetInputData(mesh);
    writer->SetFileName(staged.c_str());
    writer->SetFileTypeToBinary();
    writer->SetTextureCoordinatesNameToUV();
    ok = writer->Write();
  }
  if (!ok || capture.HasError() || !WrittenWhole(mesh, staged, ext))
  {
    throw Error("cannot write " + Quoted(DisplayPath(path)) +
      " (is the folder writable and the disk not full?)");
  }
  output.Commit();
}

} // namespace io
} // namespace lumen
