// vtkLumenWalkThroughCamera: the automated walk-through's camera (lumen::rendering::WalkThrough)
// for scripts: on the path (vtkLumenBSplinePath's output, with its Tangent and Normal frames) at
// an arc length, looking along the tangent with the frame's normal as view-up, as `lumen render
// --view walk` and the viewer place it; keyframes from path-keyframes.json turn it.
//
// Error policy: a path without the frame arrays or with fewer than two points, or a bad keyframes
// file: vtkErrorMacro naming the problem, and Apply does nothing.
#ifndef vtkLumenWalkThroughCamera_h
#define vtkLumenWalkThroughCamera_h

#include "vtkLumenRenderingModule.h"

#include <vtkObject.h>

#include <memory>
#include <string>

class vtkCamera;
class vtkPolyData;

class VTKLUMENRENDERING_EXPORT vtkLumenWalkThroughCamera : public vtkObject
{
public:
  static vtkLumenWalkThroughCamera* New();
  vtkTypeMacro(vtkLumenWalkThroughCamera, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The path to ride; false (and an error) when it has no frames. The arc length is kept
  /// (clamped to the new path).
  bool SetPath(vtkPolyData* path);

  /// The path's length in mm (0 without a path).
  double GetLength();

  ///@{
  /// Where the camera is, in mm along the path (clamped to [0, GetLength()]) or as a fraction.
  void SetArcLength(double s);
  double GetArcLength();
  void SetFraction(double fraction);
  ///@}

  /// Reads path-keyframes.json; false (and an error naming the key or the file) on a bad one.
  bool LoadKeyframes(const std::string& file);

  /// Places the camera: position, focal point FocalDistance mm ahead, view-up.
  void Apply(vtkCamera* camera);

  ///@{
  /// Distance of the focal point ahead of the camera, mm. Default 10, range [0.01, 1000].
  vtkSetClampMacro(FocalDistance, double, 0.01, 1000.0);
  vtkGetMacro(FocalDistance, double);
  ///@}

protected:
  vtkLumenWalkThroughCamera();
  ~vtkLumenWalkThroughCamera() override;

  double FocalDistance = 10.0;
  double ArcLength = 0.0;

private:
  vtkLumenWalkThroughCamera(const vtkLumenWalkThroughCamera&) = delete;
  void operator=(const vtkLumenWalkThroughCamera&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
