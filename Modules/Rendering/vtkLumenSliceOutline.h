// The surface's outline on a slice view: where the plane "height along the axis = position"
// cuts the surface's triangles, as line segments. The triangles are sorted once into slabs
// across the axis (each into every slab its extent along the axis overlaps) with their corners'
// heights, so a cut visits one slab and does one subtraction per corner: no implicit function,
// no point merging. It is a VTK source so the outline is cut only when a slice is drawn, not at
// every move of the camera. The segments are those vtkCutter gives (the same count and length;
// a corner exactly on the plane counts as above it, as vtkTriangle::Contour does, and the points
// keep the surface's precision), but each segment has its own two points.
#ifndef vtkLumenSliceOutline_h
#define vtkLumenSliceOutline_h

#include <vtkPolyDataAlgorithm.h>

#include <Eigen/Core>

#include <array>
#include <vector>

class vtkLumenSliceOutline : public vtkPolyDataAlgorithm
{
public:
  static vtkLumenSliceOutline* New();
  vtkTypeMacro(vtkLumenSliceOutline, vtkPolyDataAlgorithm);

  /// Sorts the triangles of `surface` (polygons of more corners are fanned) across `axis`
  /// (a unit vector). Throws lumen::Error when the surface has no polygons.
  void SetSurface(vtkPolyData* surface, const Eigen::Vector3d& axis);
  /// The plane's height along the axis (mm).
  void SetPosition(double position);
  double GetPosition() const { return this->Position; }

protected:
  vtkLumenSliceOutline();
  ~vtkLumenSliceOutline() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkLumenSliceOutline(const vtkLumenSliceOutline&) = delete;
  void operator=(const vtkLumenSliceOutline&) = delete;

  struct Slab
  {
    std::vector<Eigen::Vector3d> Points;
    std::vector<double> Heights; ///< each point's height along the axis
    std::vector<std::array<int, 3>> Triangles;
  };
  size_t SlabOf(double height) const;

  std::vector<Slab> Slabs;
  double Low = 0.0;
  double Thickness = 1.0;
  double Position = 0.0;
  int PointType = VTK_DOUBLE;
};

#endif
