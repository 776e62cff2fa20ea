// "Never leaves the lumen": the signed distance from a point to the lumen surface (negative
// inside), from the angle-weighted pseudonormal at the nearest surface point (Baerentzen &
// Aanaes 2005, through vtkImplicitPolyDataDistance). The surface is first given consistent,
// outward normals, so the sign does not depend on how the mesh was written.
#ifndef lumenClearance_h
#define lumenClearance_h

#include <Eigen/Core>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

class vtkImplicitPolyDataDistance;
class vtkPolyData;

namespace lumen
{
namespace path
{

class LumenClearance
{
public:
  /// Throws lumen::Error for a surface without triangles.
  explicit LumenClearance(vtkPolyData* surface);
  ~LumenClearance();
  LumenClearance(const LumenClearance&) = delete;
  LumenClearance& operator=(const LumenClearance&) = delete;

  /// Negative inside the lumen; |value| is the distance to the wall (mm).
  double SignedDistance(const Eigen::Vector3d& point) const;

private:
  vtkSmartPointer<vtkPolyData> Surface;
  vtkSmartPointer<vtkImplicitPolyDataDistance> Distance;
};

} // namespace path
} // namespace lumen

#endif
