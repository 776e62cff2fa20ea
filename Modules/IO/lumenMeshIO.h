// Reading and writing triangle meshes: VTP, legacy VTK, STL, OBJ, PLY (read and write), 3DS
// (import through vtk3DSImporter, read only), and the 2013 report's ObjBIN binary dump (read and
// write, byte-exact; see lumenObjBin.h). Meshes are in the physical (LPS, mm) frame of the volume
// they came from. Texture coordinates travel as the point data's TCoords.
#ifndef lumenMeshIO_h
#define lumenMeshIO_h

#include <vtkSmartPointer.h>

#include <filesystem>
#include <string>

class vtkPolyData;

namespace lumen
{
namespace io
{

/// Reads a mesh by extension (.vtp, .vtk, .stl, .obj, .ply, .3ds, .objbin/.bin). An STL mesh, and
/// an untextured triangle soup in another format (no point shared by two polygons), has its
/// coincident points merged (within 1e-6 of its size) and its winding made consistent, with a
/// message saying how many points were merged: STL stores three corners per triangle. Throws
/// lumen::Error naming the file for a missing, truncated, garbage or unknown-extension file.
vtkSmartPointer<vtkPolyData> ReadMesh(const std::filesystem::path& path);

/// Writes a mesh by extension (.vtp, .vtk, .stl, .obj, .ply, .objbin/.bin), atomically.
void WriteMesh(vtkPolyData* mesh, const std::filesystem::path& path);

/// The mesh as triangles for a triangles-only format (STL, ObjBIN): polygons and strips split,
/// vertex and line cells dropped with a warning. Throws lumen::Error naming `name` when no
/// triangle is left. `format` names the format in messages.
vtkSmartPointer<vtkPolyData> TrianglesForWriting(
  vtkPolyData* mesh, const std::string& name, const std::string& format);

/// True when the path's extension is one ReadMesh understands.
bool IsMeshPath(const std::filesystem::path& path);

} // namespace io
} // namespace lumen

#endif
