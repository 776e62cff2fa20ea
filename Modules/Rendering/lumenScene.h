// What a run produced, ready to be drawn: the lumen surface, its decimated model-view copy, the
// lapped-textured surface and its texture, the walk-through path with its rotation-minimising
// frames, and the patient's bones from the same CT as context. The actors are built once; Show
// sets a renderer up for one of the views. The viewer shows these renderers, `lumen render`
// writes them to images: neither holds rendering logic of its own.
//
// - model: the decimated copy (the report's 28,547 triangles) from the front;
// - external: the full surface (opaque or translucent) with the bones (a +250 HU iso-surface of
//   the CT, decimated; none for a colour or mask volume) and the path, from the front;
// - internal: the endoscope's view from the path at an arc length, looking along the tangent,
//   wide angle (110 degrees), lit by a lamp at the tip, into the lapped texture (or the shader's
//   mucosa when there is none);
// - walk: the same camera on the path's frame (view-up the frame's normal, so it does not spin
//   about the tangent), with the route ahead drawn as a line.
#ifndef lumenScene_h
#define lumenScene_h

#include <vtkActor.h> // complete types: the scene holds its actors and data by smart pointer
#include <vtkImageData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "lumenWalkThrough.h"
#include "vtkLumenPathCuller.h"

#include <Eigen/Core>

#include <memory>

#include <string>
#include <vector>

class vtkRenderer;

namespace lumen
{
namespace rendering
{

enum class View
{
  Model,
  External,
  Internal,
  Walk,
};

/// "model", "external", "internal", "walk".
const char* ViewName(View view);
/// Throws lumen::ParameterError(key, ...) listing the views for an unknown name.
View ParseView(const std::string& name, const std::string& key = "view");
std::vector<std::string> ViewNames();

struct SceneData
{
  vtkSmartPointer<vtkPolyData> Surface;  ///< the full lumen surface (required)
  vtkSmartPointer<vtkPolyData> Model;    ///< the decimated copy; default: the surface
  vtkSmartPointer<vtkPolyData> Textured; ///< lapped texture coordinates (with Texture)
  vtkSmartPointer<vtkImageData> Texture; ///< the image the coordinates map into
  vtkSmartPointer<vtkPolyData> Path;     ///< the walk-through, with its frame arrays
  vtkSmartPointer<vtkImageData> Volume;  ///< the CT, for the bones
  vtkSmartPointer<vtkPolyData> Bones;    ///< the bones made before (ExtractBones); null: made
                                         ///< from Volume
};

struct SceneOptions
{
  double BoneThreshold = 250.0;  ///< HU of the bones' iso-surface
  int BoneTriangles = 150000;    ///< the bones are decimated to about this many triangles
  double FieldOfView = 110.0;    ///< degrees, [30, 170], the endoscope's
  bool TranslucentLumen = false; ///< external view: the surface at 35 % opacity
  int TrianglesPerChunk = 20000; ///< the inside views' actors: spatial chunks of this size
  /// While the camera moves (SetMoving), the inside views draw at 1/this of the width and
  /// height, [1, 8].
  int MovingResolutionFactor = 2;
};

class Scene
{
public:
  /// Builds the actors. Throws lumen::Error when the surface has no triangles, the path has no
  /// ArcLength/Tangent/Normals arrays or lies outside the surface, or the textured surface has
  /// no texture coordinates; lumen::ParameterError for options out of range.
  Scene(SceneData data, const SceneOptions& options = {});
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  bool HasPath() const { return this->Data.Path != nullptr; }
  bool HasBones() const { return this->Bones != nullptr; }
  /// The path's length (mm); 0 without a path.
  double GetPathLength() const;
  /// The pose on the path's rotation-minimising frame at `arcLength` (mm, in [0, length]), as
  /// the walk-through has it. Throws lumen::ParameterError("at", ...) outside the path.
  CameraPose PathPose(double arcLength) const;
  /// The path (null without one).
  vtkPolyData* GetPath() const { return this->Data.Path; }

  /// Sets `renderer` up for `view` (its actors, lights and camera); internal and walk views
  /// put the camera at `arcLength` on the path. Throws lumen::ParameterError when the view needs
  /// a path and there is none.
  void Show(View view, vtkRenderer* renderer, double arcLength = 0.0) const;

  /// Sets `renderer` up for the view from inside the lumen at `pose` (the fly-through's camera,
  /// which needs no path): the inside actors, the lamp at the tip and the endoscope's camera.
  void ShowInside(vtkRenderer* renderer, const CameraPose& pose) const;

  /// Puts `pose` on the renderer's camera with the endoscope's field of view and near/far
  /// planes for a view from inside the lumen.
  void PlaceEndoscope(vtkRenderer* renderer, const CameraPose& pose) const;

  /// Call with true while the camera moves (each frame of a flight, a key held down, a drag) and
  /// with false when it stops, then render once more: moving frames are drawn at
  /// 1/MovingResolutionFactor of the resolution and scaled up (vtkLumenReducedResolutionPass),
  /// without the wall beyond the bends in sight along the path (vtkLumenPathCuller, which the
  /// inside views add to the renderer and which measures the path's visibility at the first
  /// moving frame), the still frame in full detail. Show leaves the renderer still.
  /// vtkLumenEndoscopeStyle does this by itself (FastWhileMoving).
  void SetMoving(vtkRenderer* renderer, bool moving) const;

  vtkPolyData* GetBones() const { return this->Bones; }
  /// The decimated model-view copy (the surface when there is none).
  vtkPolyData* GetModel() const { return this->Data.Model; }

  /// Colours the external view's surface by coverage: seen wall in the mucosa's pink, unseen
  /// wall in blue (one flag per surface cell, Coverage::GetSeen); nullptr: the plain surface.
  /// Throws lumen::Error when `seen` does not have one flag per cell.
  void ShowSeen(const std::vector<unsigned char>* seen);

private:
  void BuildActors();
  void ShowFromFront(vtkRenderer* renderer, vtkActor* main) const;
  vtkSmartPointer<vtkActor> PathAhead(double arcLength) const;

  SceneData Data;
  SceneOptions Options;
  vtkSmartPointer<vtkPolyData> Bones;
  vtkSmartPointer<vtkActor> ModelActor;
  vtkSmartPointer<vtkActor> SurfaceActor;
  vtkSmartPointer<vtkActor> BonesActor;
  vtkSmartPointer<vtkActor> PathActor;
  std::vector<vtkSmartPointer<vtkActor>> InsideActors;
  vtkSmartPointer<vtkLumenPathCuller> Culler; ///< inside views, while moving; with a path
  std::unique_ptr<WalkThrough> Walk;
};

/// The bones of a CT volume as context: the iso-surface at `threshold` HU on a grid of at most
/// about 2 mm, decimated to about `triangles`. Null for a colour (several components) or
/// mask-like (unsigned char) volume, or one with nothing above the threshold.
vtkSmartPointer<vtkPolyData> ExtractBones(vtkImageData* volume, double threshold, int triangles);

} // namespace rendering
} // namespace lumen

#endif
