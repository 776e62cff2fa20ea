// Synthetic closed tubes for the Path tests and benchmarks: a circular cross-section of a given
// radius swept along an analytic centreline, with flat end caps, so the true centreline is known.
#ifndef lumenTubeMesh_h
#define lumenTubeMesh_h

#include <Eigen/Geometry>

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cmath>
#include <functional>

namespace lumen
{
namespace test
{

using Curve = std::function<Eigen::Vector3d(double)>;

/// A closed tube around `curve` on [t0, t1]: `rings` cross-sections of `sides` vertices each,
/// capped at both ends by a centre vertex. 2 * sides * rings triangles in all (about).
inline vtkSmartPointer<vtkPolyData> MakeTube(
  const Curve& curve, double t0, double t1, int rings, int sides, double radius)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  const double h = 1e-5 * (t1 - t0);
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int i = 0; i < rings; ++i)
  {
    const double t = t0 + (t1 - t0) * i / (rings - 1);
    const Eigen::Vector3d c = curve(t);
    const Eigen::Vector3d tangent = (curve(t + h) - curve(t - h)).normalized();
    if (i == 0)
    {
      Eigen::Index axis = 0;
      tangent.cwiseAbs().minCoeff(&axis);
      normal = Eigen::Vector3d::Unit(axis);
    }
    normal = (normal - normal.dot(tangent) * tangent).normalized(); // transported frame
    const Eigen::Vector3d binormal = tangent.cross(normal);
    for (int k = 0; k < sides; ++k)
    {
      const double a = 2.0 * 3.14159265358979323846 * k / sides;
      const Eigen::Vector3d p = c + radius * (std::cos(a) * normal + std::sin(a) * binormal);
      points->InsertNextPoint(p.data());
    }
  }
  for (int i = 0; i + 1 < rings; ++i)
  {
    for (int k = 0; k < sides; ++k)
    {
      const vtkIdType a = i * sides + k;
      const vtkIdType b = i * sides + (k + 1) % sides;
      const vtkIdType c = (i + 1) * sides + k;
      const vtkIdType d = (i + 1) * sides + (k + 1) % sides;
      const vtkIdType t1v[3] = { a, b, d };
      const vtkIdType t2v[3] = { a, d, c };
      polys->InsertNextCell(3, t1v);
      polys->InsertNextCell(3, t2v);
    }
  }
  const vtkIdType first = points->InsertNextPoint(curve(t0).data());
  const vtkIdType last = points->InsertNextPoint(curve(t1).data());
  for (int k = 0; k < sides; ++k)
  {
    const vtkIdType a = k;
    const vtkIdType b = (k + 1) % sides;
    const vtkIdType capStart[3] = { first, b, a };
    polys->InsertNextCell(3, capStart);
    const vtkIdType c = (rings - 1) * sides + k;
    const vtkIdType d = (rings - 1) * sides + (k + 1) % sides;
    const vtkIdType capEnd[3] = { last, c, d };
    polys->InsertNextCell(3, capEnd);
  }
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  return mesh;
}

/// A helix of radius a and pitch 2*pi*b around the z axis.
inline Curve Helix(double a, double b)
{
  return [a, b](double t) { return Eigen::Vector3d(a * std::cos(t), a * std::sin(t), b * t); };
}

/// An L-shaped centreline with a tight bend (radius 8 mm) on t in [0, 3]: down the z axis from
/// z = 88 to 8, a quarter circle, then along x to 88. A tube of radius 5 mm around it is where a
/// few control points cut the corner through the wall.
inline Curve LBend()
{
  return [](double t)
  {
    if (t < 1.0)
    {
      return Eigen::Vector3d(0, 0, 80 * (1 - t) + 8);
    }
    if (t < 2.0)
    {
      const double a = 0.5 * M_PI * (t - 1.0);
      return Eigen::Vector3d(8 - 8 * std::cos(a), 0, 8 - 8 * std::sin(a));
    }
    return Eigen::Vector3d(8 + 80 * (t - 2.0), 0, 0);
  };
}

inline Curve StraightLine(const Eigen::Vector3d& from, const Eigen::Vector3d& to)
{
  return [from, to](double t) { return Eigen::Vector3d(from + t * (to - from)); };
}

} // namespace test
} // namespace lumen

#endif
