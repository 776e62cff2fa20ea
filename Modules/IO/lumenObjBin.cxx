#include "lumenObjBin.h"

#include "lumenMeshIO.h"

#include "lumenError.h"
#include "lumenLog.h"
#include "lumenOutput.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

#include <cstring>
#include <fstream>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace
{

std::uint32_t GetU32(const unsigned char* p)
{
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
    (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

float GetF32(const unsigned char* p)
{
  const std::uint32_t bits = GetU32(p);
  float value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

void PutU32(std::string& out, std::uint32_t v)
{
  const char bytes[4] = { static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
    static_cast<char>((v >> 16) & 0xff), static_cast<char>((v >> 24) & 0xff) };
  out.append(bytes, 4);
}

void PutF32(std::string& out, float value)
{
  std::uint32_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  PutU32(out, bits);
}

/// The length check shared by the file reader (before allocating) and the buffer parser.
void CheckLength(
  std::uint64_t size, const std::string& name, std::uint32_t numVert, std::uint32_t numPoly)
{
  const std::uint64_t expected = ObjBinExpectedSize(numVert, numPoly);
  if (size < expected)
  {
    throw Error("cannot read " + Quoted(name) + ": truncated ObjBIN file (its counts, " +
      std::to_string(numVert) + " points and " + std::to_string(numPoly) + " triangles, need " +
      std::to_string(expected) + " bytes; it has " + std::to_string(size) + ")");
  }
  if (size > expected)
  {
    throw Error("cannot read " + Quoted(name) + ": not an ObjBIN file (its counts, " +
      std::to_string(numVert) + " points and " + std::to_string(numPoly) + " triangles, need " +
      std::to_string(expected) + " bytes; it has " + std::to_string(size) + ")");
  }
}

} // namespace

std::uint64_t ObjBinExpectedSize(std::uint32_t numVert, std::uint32_t numPoly)
{
  return 8u + 20u * static_cast<std::uint64_t>(numVert) + 12u * static_cast<std::uint64_t>(numPoly);
}

ObjBinData ParseObjBin(const unsigned char* bytes, std::size_t size, const std::string& name)
{
  if (size < 8)
  {
    throw Error("cannot read " + Quoted(name) + ": truncated ObjBIN file (" + std::to_string(size) +
      " bytes, shorter than its 8-byte header)");
  }
  const std::uint32_t numVert = GetU32(bytes);
  const std::uint32_t numPoly = GetU32(bytes + 4);
  CheckLength(size, name, numVert, numPoly);

  ObjBinData data;
  data.Points.resize(3 * static_cast<size_t>(numVert));
  data.Triangles.resize(3 * static_cast<size_t>(numPoly));
  data.TCoords.resize(2 * static_cast<size_t>(numVert));
  const unsigned char* p = bytes + 8;
  for (float& v : data.Points)
  {
    v = GetF32(p);
    p += 4;
  }
  for (size_t i = 0; i < data.Triangles.size(); ++i)
  {
    const std::uint32_t index = GetU32(p);
    p += 4;
    if (index >= numVert)
    {
      throw Error("cannot read " + Quoted(name) + ": triangle " + std::to_string(i / 3) +
        " uses point " + std::to_string(index) + " but the file has " + std::to_string(numVert) +
        " points");
    }
    data.Triangles[i] = index;
  }
  for (float& v : data.TCoords)
  {
    v = GetF32(p);
    p += 4;
  }
  return data;
}

std::string SerializeObjBin(const ObjBinData& data)
{
  const size_t numVert = data.Points.size() / 3;
  const size_t numPoly = data.Triangles.size() / 3;
  if (numVert > 0xffffffffu || numPoly > 0xffffffffu)
  {
    throw Error("ObjBIN holds at most 2^32-1 points and triangles");
  }
  if (!data.TCoords.empty() && data.TCoords.size() != 2 * numVert)
  {
    throw Error("ObjBIN: texture coordinates must be 2 per point");
  }
  std::string out;
  out.reserve(static_cast<size_t>(
    ObjBinExpectedSize(static_cast<std::uint32_t>(numVert), static_cast<std::uint32_t>(numPoly))));
  PutU32(out, static_cast<std::uint32_t>(numVert));
  PutU32(out, static_cast<std::uint32_t>(numPoly));
  for (size_t i = 0; i < 3 * numVert; ++i)
  {
    PutF32(out, data.Points[i]);
  }
  for (size_t i = 0; i < 3 * numPoly; ++i)
  {
    PutU32(out, data.Triangles[i]);
  }
  for (size_t i = 0; i < 2 * numVert; ++i)
  {
    PutF32(out, data.TCoords.empty() ? 0.0f : data.TCoords[i]);
  }
  return out;
}

ObjBinData ObjBinFromPolyData(vtkPolyData* mesh, const std::string& name)
{
  vtkSmartPointer<vtkPolyData> triangles = TrianglesForWriting(mesh, name, "ObjBIN");
  const vtkIdType numVert = triangles->GetNumberOfPoints();
  if (numVert > static_cast<vtkIdType>(0xffffffffu) ||
    triangles->GetNumberOfPolys() > static_cast<vtkIdType>(0xffffffffu))
  {
    throw Error("cannot write " + Quoted(name) + ": ObjBIN holds at most 2^32-1 points");
  }
  ObjBinData data;
  data.Points.resize(3 * static_cast<size_t>(numVert));
  for (vtkIdType i = 0; i < numVert; ++i)
  {
    double x[3];
    triangles->GetPoint(i, x);
    for (int c = 0; c < 3; ++c)
    {
      data.Points[3 * static_cast<size_t>(i) + c] = static_cast<float>(x[c]);
    }
  }
  vtkCellArray* polys = triangles->GetPolys();
  data.Triangles.reserve(3 * static_cast<size_t>(polys->GetNumberOfCells()));
  vtkNew<vtkIdList> cell;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    polys->GetCellAtId(c, cell);
    for (vtkIdType k = 0; k < cell->GetNumberOfIds(); ++k)
    {
      data.Triangles.push_back(static_cast<std::uint32_t>(cell->GetId(k)));
    }
  }
  vtkDataArray* tcoords = triangles->GetPointData()->GetTCoords();
  if (tcoords && tcoords->GetNumberOfComponents() >= 2 && tcoords->GetNumberOfTuples() == numVert)
  {
    data.TCoords.resize(2 * static_cast<size_t>(numVert));
    for (vtkIdType i = 0; i < numVert; ++i)
    {
      data.TCoords[2 * static_cast<size_t>(i)] = static_cast<float>(tcoords->GetComponent(i, 0));
      data.TCoords[2 * static_cast<size_t>(i) + 1] =
        static_cast<float>(tcoords->GetComponent(i, 1));
    }
  }
  return data;
}

vtkSmartPointer<vtkPolyData> PolyDataFromObjBin(const ObjBinData& data)
{
  const vtkIdType numVert = static_cast<vtkIdType>(data.Points.size() / 3);
  const vtkIdType numPoly = static_cast<vtkIdType>(data.Triangles.size() / 3);
  vtkNew<vtkFloatArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(numVert);
  std::copy_n(data.Points.data(), 3 * numVert, coordinates->GetPointer(0));
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);

  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(numPoly + 1);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(3 * numPoly);
  for (vtkIdType c = 0; c <= numPoly; ++c)
  {
    offsets->SetValue(c, 3 * c);
  }
  for (vtkIdType i = 0; i < 3 * numPoly; ++i)
  {
    connectivity->SetValue(i, static_cast<vtkIdType>(data.Triangles[static_cast<size_t>(i)]));
  }
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);

  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetName("TCoords");
  tcoords->SetNumberOfComponents(2);
  tcoords->SetNumberOfTuples(numVert);
  if (data.TCoords.size() == 2 * static_cast<size_t>(numVert))
  {
    std::copy_n(data.TCoords.data(), 2 * numVert, tcoords->GetPointer(0));
  }
  else
  {
    tcoords->Fill(0.0);
  }
  mesh->GetPointData()->SetTCoords(tcoords);
  return mesh;
}

vtkSmartPointer<vtkPolyData> ReadObjBin(const fs::path& path)
{
  const std::string name = path.string();
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec)
  {
    throw Error("cannot read " + Quoted(name) + ": " + ec.message());
  }
  std::ifstream stream(path, std::ios::binary);
  unsigned char header[8];
  if (!stream || size < 8 || !stream.read(reinterpret_cast<char*>(header), 8))
  {
    throw Error("cannot read " + Quoted(name) + ": truncated ObjBIN file (" + std::to_string(size) +
      " bytes, shorter than its 8-byte header)");
  }
  // The counts must agree with the file's length before anything is allocated for them.
  CheckLength(size, name, GetU32(header), GetU32(header + 4));
  std::string bytes(static_cast<size_t>(size), '\0');
  std::memcpy(&bytes[0], header, 8);
  if (!stream.read(&bytes[8], static_cast<std::streamsize>(size - 8)))
  {
    throw Error("cannot read " + Quoted(name) + ": read error");
  }
  return PolyDataFromObjBin(
    ParseObjBin(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), name));
}

void WriteObjBin(vtkPolyData* mesh, const fs::path& path)
{
  const std::string bytes = SerializeObjBin(ObjBinFromPolyData(mesh, path.string()));
  OutputTransaction output(path.parent_path());
  const fs::path staged = output.Stage(path.filename().string());
  {
    std::ofstream stream(staged, std::ios::binary);
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    stream.close();
    if (!stream)
    {
      throw Error("cannot write " + Quoted(DisplayPath(path).string()) +
        " (is the folder writable and the disk not full?)");
    }
  }
  output.Commit();
}

} // namespace io
} // namespace lumen
