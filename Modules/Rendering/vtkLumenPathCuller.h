// vtkLumenPathCuller: drops the parts of a lumen's wall that lie beyond the bends ahead of and
// behind the camera. A lumen is a curved tube: a line of sight from inside it ends at the wall
// within a bend or two, so most of a long colon is hidden even where it lies inside the view
// frustum (the next loop behind the wall in front). The visibility is taken from the path: for
// each path sample, how far along the path a straight segment from it stays clear of the wall
// (tested against the surface's wall locator), widened by a margin of the lumen's width; a part
// of the wall (an actor, a spatial chunk of the surface) is drawn when the path samples nearest
// to it meet that window around the sample nearest the camera. It is a sampled estimate, not a
// proof, so the culler acts only while the renderer draws a moving camera's frames (a
// vtkLumenReducedResolutionPass installed by lumen::rendering::SetMoving): the still picture is
// always drawn whole.
#ifndef vtkLumenPathCuller_h
#define vtkLumenPathCuller_h

#include <vtkActor.h> // the actors are held by smart pointer
#include <vtkCuller.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>

#include <vector>

class vtkLumenPathCuller : public vtkCuller
{
public:
  static vtkLumenPathCuller* New();
  vtkTypeMacro(vtkLumenPathCuller, vtkCuller);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The wall `surface`, the `path` (its points, in order) and the `actors` that draw the wall
  /// (poly data mappers' actors: chunks of it). Every window is widened by `marginRadii` (>= 0)
  /// times the lumen's largest radius along the path (the wall around the farthest sample in
  /// sight is seen too). Cheap: the visibility is measured at the first moving frame (Build).
  void SetInput(vtkPolyData* surface, vtkPolyData* path,
    const std::vector<vtkSmartPointer<vtkActor>>& actors, double marginRadii = 3.0);

  /// Measures the visibility along the path and which path samples each actor lies nearest to
  /// (a wall locator over the surface and a few segment tests per sample).
  void Build();

  /// While `ren` draws through a vtkLumenReducedResolutionPass: removes from the list the
  /// registered actors outside the window of the path sample nearest the active camera (other
  /// props are kept). Otherwise it keeps every prop.
  double Cull(vtkRenderer* ren, vtkProp** propList, int& listLength, int& initialized) override;

  /// The window of sample `i`: the first and last path samples a camera there may see.
  std::pair<int, int> GetWindow(int i) const { return this->Windows[static_cast<size_t>(i)]; }
  int GetNumberOfSamples() const { return static_cast<int>(this->Samples.size()); }
  /// How many registered actors the last Cull removed.
  int GetNumberOfCulled() const { return this->NumberOfCulled; }

protected:
  vtkLumenPathCuller();
  ~vtkLumenPathCuller() override;

  int NearestSample(const Eigen::Vector3d& x) const;

  struct Part
  {
    vtkActor* Actor; ///< one of Actors
    int First;       ///< the path samples nearest to its points, from First to Last
    int Last;
  };
  vtkSmartPointer<vtkPolyData> Surface;
  vtkSmartPointer<vtkPolyData> Path;
  std::vector<vtkSmartPointer<vtkActor>> Actors;
  double MarginRadii = 3.0;
  bool Built = false;
  std::vector<Eigen::Vector3d> Samples;
  std::vector<std::pair<int, int>> Windows;
  std::vector<Part> Parts;
  int NumberOfCulled = 0;

private:
  vtkLumenPathCuller(const vtkLumenPathCuller&) = delete;
  void operator=(const vtkLumenPathCuller&) = delete;
};

#endif
