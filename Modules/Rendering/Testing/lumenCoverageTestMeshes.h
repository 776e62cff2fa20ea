// Test surfaces for the coverage and the unfolded view: a straight closed tube and a tube with a
// blind side pocket, both with known geometry.
#ifndef lumenCoverageTestMeshes_h
#define lumenCoverageTestMeshes_h

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>

namespace lumen
{
namespace test
{

/// A closed tube of radius `r` along +x from 0 to `length`: `rings` rings of `sides` points,
/// each ring's quads split in two, and a fan cap at each end.
inline vtkSmartPointer<vtkPolyData> MakeTube(double length, double r, int rings, int sides)
{
  vtkNew<vtkPoints> points;
  for (int i = 0; i < rings; ++i)
  {
    for (int k = 0; k < sides; ++k)
    {
      const double a = 2 * M_PI * k / sides;
      points->InsertNextPoint(length * i / (rings - 1), r * std::cos(a), r * std::sin(a));
    }
  }
  const vtkIdType first = points->InsertNextPoint(0, 0, 0);
  const vtkIdType last = points->InsertNextPoint(length, 0, 0);
  vtkNew<vtkCellArray> polys;
  for (int i = 0; i + 1 < rings; ++i)
  {
    for (int k = 0; k < sides; ++k)
    {
      const vtkIdType a = i * sides + k;
      const vtkIdType b = i * sides + (k + 1) % sides;
      const vtkIdType t1[3] = { a, b + sides, b };
      const vtkIdType t2[3] = { a, a + sides, b + sides };
      polys->InsertNextCell(3, t1);
      polys->InsertNextCell(3, t2);
    }
  }
  for (int k = 0; k < sides; ++k)
  {
    const vtkIdType c1[3] = { first, k, (k + 1) % sides };
    const vtkIdType c2[3] = { last, (rings - 1) * sides + (k + 1) % sides,
      (rings - 1) * sides + k };
    polys->InsertNextCell(3, c1);
    polys->InsertNextCell(3, c2);
  }
  auto tube = vtkSmartPointer<vtkPolyData>::New();
  tube->SetPoints(points);
  tube->SetPolys(polys);
  return tube;
}

/// A walk-through along +x at y = z = 0 from `from` to `to` in steps of `step`, with the arrays
/// `lumen path` writes that the coverage and unfolded view read (Tangent +x, Normal +y,
/// Binormal +z, ArcLength) and, when `radius` > 0, Radius.
inline vtkSmartPointer<vtkPolyData> MakeAxisPath(
  double from, double to, double step, double radius = 0.0)
{
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> tangent, normal, binormal, arc;
  tangent->SetName("Tangent");
  normal->SetName("Normal");
  binormal->SetName("Binormal");
  arc->SetName("ArcLength");
  for (auto* a : { tangent.Get(), normal.Get(), binormal.Get() })
  {
    a->SetNumberOfComponents(3);
  }
  const int count = static_cast<int>(std::floor((to - from) / step + 1e-9)) + 1;
  vtkNew<vtkPolyLine> line;
  for (int i = 0; i < count; ++i)
  {
    points->InsertNextPoint(from + i * step, 0, 0);
    tangent->InsertNextTuple3(1, 0, 0);
    normal->InsertNextTuple3(0, 1, 0);
    binormal->InsertNextTuple3(0, 0, 1);
    arc->InsertNextValue(i * step);
    line->GetPointIds()->InsertNextId(i);
  }
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(line);
  auto path = vtkSmartPointer<vtkPolyData>::New();
  path->SetPoints(points);
  path->SetLines(lines);
  for (auto* a : { tangent.Get(), normal.Get(), binormal.Get() })
  {
    path->GetPointData()->AddArray(a);
  }
  path->GetPointData()->AddArray(arc);
  if (radius > 0.0)
  {
    vtkNew<vtkDoubleArray> radii;
    radii->SetName("Radius");
    radii->SetNumberOfTuples(count);
    radii->Fill(radius);
    path->GetPointData()->AddArray(radii);
  }
  return path;
}

/// Geometry of MakePocketTube: a tube of radius 10 along x from 0 to 120, and a blind pocket
/// off its side wall at x = 60: a neck of radius 1.5 along +y from the wall to y = 18 and a
/// sphere of radius 5 centred at y = 23. Rays from the axis that pass the neck are within 21° of
/// the y axis, so from poses looking along the axis (half-angle 55°) the sphere is never seen.
struct PocketGeometry
{
  double Length = 120.0, Radius = 10.0, PocketX = 60.0;
  double NeckRadius = 1.5, NeckEnd = 18.0, SphereY = 23.0, SphereRadius = 5.0;
};

/// The pocket tube as the zero level of a distance-like function on a 0.4 mm grid.
inline vtkSmartPointer<vtkPolyData> MakePocketTube(const PocketGeometry& g = {})
{
  const double h = 0.4;
  vtkNew<vtkImageData> image;
  const double origin[3] = { -2.0, -12.0, -12.0 };
  const int dims[3] = { static_cast<int>((g.Length + 4.0) / h) + 1,
    static_cast<int>((g.SphereY + g.SphereRadius + 14.0) / h) + 1, static_cast<int>(24.0 / h) + 1 };
  image->SetOrigin(origin);
  image->SetSpacing(h, h, h);
  image->SetDimensions(dims);
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfTuples(vtkIdType(dims[0]) * dims[1] * dims[2]);
  vtkIdType index = 0;
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i, ++index)
      {
        const double x = origin[0] + i * h, y = origin[1] + j * h, z = origin[2] + k * h;
        const double tube =
          std::max(std::hypot(y, z) - g.Radius, std::abs(x - 0.5 * g.Length) - 0.5 * g.Length);
        const double neck = std::max(
          std::hypot(x - g.PocketX, z) - g.NeckRadius, std::max(y - g.NeckEnd - 1.0, 5.0 - y));
        const double sphere =
          std::sqrt((x - g.PocketX) * (x - g.PocketX) + (y - g.SphereY) * (y - g.SphereY) + z * z) -
          g.SphereRadius;
        values->SetValue(index, std::min(tube, std::min(neck, sphere)));
      }
    }
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->ShallowCopy(contour->GetOutput());
  return surface;
}

} // namespace test
} // namespace lumen

#endif
