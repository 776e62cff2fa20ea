// A large mesh drawn as spatial chunks, so the renderer's frustum culling (vtkRenderer's default
// vtkFrustumCoverageCuller works per actor) drops what is behind or beside the camera: inside a
// long lumen the endoscope sees a small part of the wall, and a single actor would still send
// every triangle down the pipeline each frame. The chunks look exactly like the whole.
#ifndef lumenChunkedActors_h
#define lumenChunkedActors_h

#include <vtkActor.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <vector>

namespace lumen
{
namespace rendering
{

/// The triangles of `mesh` split by a k-d split of their centroids (at the median of the longest
/// axis) into parts of at most `trianglesPerChunk` (>= 1) triangles, each with its own copy of
/// the points it uses and their point data (normals, texture coordinates).
std::vector<vtkSmartPointer<vtkPolyData>> SplitIntoChunks(vtkPolyData* mesh, int trianglesPerChunk);

/// `actor` (a poly data mapper's) as one actor per chunk of its mesh, sharing its property,
/// texture and shader property and copying its mapper's settings. An actor whose mesh has no
/// more than `trianglesPerChunk` triangles comes back as it is.
std::vector<vtkSmartPointer<vtkActor>> ChunkActor(vtkActor* actor, int trianglesPerChunk = 20000);

} // namespace rendering
} // namespace lumen

#endif
