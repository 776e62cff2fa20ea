// The 2013 report's ObjBIN mesh dump, read and written exactly. The layout (all little-endian):
//   offset 0  uint32 numVert
//   offset 4  uint32 numPoly
//   offset 8  float32 x, y, z     x numVert
//   then      uint32 a, b, c      x numPoly   (0-based point indices of each triangle)
//   then      float32 u, v        x numVert   (texture coordinates)
// A mesh without texture coordinates is written with u = v = 0 for every point; reading gives
// the point data's TCoords back, so writing what was read gives the same bytes. The reader checks
// the counts against the file's length before allocating anything, so a truncated file or an
// absurd count (numVert = 2^31) is refused at once; an index out of range is an error too.
#ifndef lumenObjBin_h
#define lumenObjBin_h

#include <vtkSmartPointer.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

class vtkPolyData;

namespace lumen
{
namespace io
{

/// An ObjBIN file's content as plain arrays (xyz per point, abc per triangle, uv per point).
struct ObjBinData
{
  std::vector<float> Points;
  std::vector<std::uint32_t> Triangles;
  std::vector<float> TCoords;
};

/// The file length the two counts imply (8 + 20 numVert + 12 numPoly bytes).
std::uint64_t ObjBinExpectedSize(std::uint32_t numVert, std::uint32_t numPoly);

/// Decodes the bytes of an ObjBIN file. `name` names the file in error messages. Throws
/// lumen::Error for a short or over-long buffer, or a triangle index >= numVert.
ObjBinData ParseObjBin(const unsigned char* bytes, std::size_t size, const std::string& name);

/// Encodes `data` (TCoords empty: zeros) as ObjBIN bytes.
std::string SerializeObjBin(const ObjBinData& data);

/// The triangles, float points and TCoords of a mesh; polygons and strips are triangulated,
/// vertices and lines are left out (with a warning). Throws when no triangle is left.
ObjBinData ObjBinFromPolyData(vtkPolyData* mesh, const std::string& name);

/// A vtkPolyData with float points, triangle polys and a 2-component float "TCoords" array.
vtkSmartPointer<vtkPolyData> PolyDataFromObjBin(const ObjBinData& data);

/// Reads an ObjBIN file; checks the length against the counts before reading the body.
vtkSmartPointer<vtkPolyData> ReadObjBin(const std::filesystem::path& path);

/// Writes an ObjBIN file atomically.
void WriteObjBin(vtkPolyData* mesh, const std::filesystem::path& path);

} // namespace io
} // namespace lumen

#endif
