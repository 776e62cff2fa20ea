// Meshes for the mesh and texture tests, made in code: tubes, spheres, marching cubes of an
// analytic field, random triangle soups, shuffled ids, and meshes with non-manifold edges.
#ifndef lumenTestMeshes_h
#define lumenTestMeshes_h

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace lumen
{
namespace test
{

/// Each polyline of `data` as its own polydata.
inline std::vector<vtkSmartPointer<vtkPolyData>> Lines(vtkPolyData* data)
{
  std::vector<vtkSmartPointer<vtkPolyData>> lines;
  auto it = vtk::TakeSmartPointer(data->GetLines()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> cells;
    cells->InsertNextCell(size);
    for (vtkIdType k = 0; k < size; ++k)
    {
      cells->InsertCellPoint(points->InsertNextPoint(data->GetPoint(ids[k])));
    }
    auto line = vtkSmartPointer<vtkPolyData>::New();
    line->SetPoints(points);
    line->SetLines(cells);
    lines.push_back(line);
  }
  return lines;
}

inline vtkSmartPointer<vtkPolyData> MakePolyData(
  const std::vector<double>& xyz, const std::vector<vtkIdType>& triangles)
{
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(xyz.size() / 3));
  for (size_t i = 0; i < xyz.size() / 3; ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), &xyz[3 * i]);
  }
  vtkNew<vtkCellArray> polys;
  for (size_t t = 0; t < triangles.size() / 3; ++t)
  {
    polys->InsertNextCell(3, &triangles[3 * t]);
  }
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  return mesh;
}

/// A Moebius strip of `segments` x `across` quads split in two (radius 10, width 4): one
/// side, so no orientation of its triangles agrees across every edge.
inline vtkSmartPointer<vtkPolyData> MakeMoebiusStrip(int segments, int across)
{
  std::vector<double> xyz;
  std::vector<vtkIdType> tri;
  for (int i = 0; i < segments; ++i)
  {
    const double a = 2.0 * M_PI * i / segments;
    for (int j = 0; j <= across; ++j)
    {
      const double w = 4.0 * (static_cast<double>(j) / across - 0.5);
      const double r = 10.0 + w * std::cos(0.5 * a);
      xyz.insert(xyz.end(), { r * std::cos(a), r * std::sin(a), w * std::sin(0.5 * a) });
    }
  }
  const int row = across + 1;
  for (int i = 0; i < segments; ++i)
  {
    for (int j = 0; j < across; ++j)
    {
      // The last segment joins the first one turned over (j -> across - j).
      const bool last = i == segments - 1;
      const vtkIdType a = i * row + j, b = i * row + j + 1;
      const vtkIdType c = last ? across - j - 1 : (i + 1) * row + j + 1;
      const vtkIdType d = last ? across - j : (i + 1) * row + j;
      tri.insert(tri.end(), { a, b, c, a, c, d });
    }
  }
  return MakePolyData(xyz, tri);
}

/// An open tube along z: `around` x `along` quads split in two, radius r, length h. It has
/// 2 * around * along triangles and 2 * around boundary edges.
inline vtkSmartPointer<vtkPolyData> MakeTube(
  int around, int along, double r = 10.0, double h = 100.0)
{
  std::vector<double> xyz;
  std::vector<vtkIdType> tri;
  for (int j = 0; j <= along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const double a = 2.0 * M_PI * i / around;
      xyz.insert(xyz.end(), { r * std::cos(a), r * std::sin(a), h * j / along });
    }
  }
  for (int j = 0; j < along; ++j)
  {
    for (int i = 0; i < around; ++i)
    {
      const vtkIdType a = j * around + i, b = j * around + (i + 1) % around;
      const vtkIdType c = a + around, d = b + around;
      tri.insert(tri.end(), { a, b, d, a, d, c });
    }
  }
  return MakePolyData(xyz, tri);
}

/// A cylinder patch (angle `span` < 2 pi): developable, with boundary all round.
inline vtkSmartPointer<vtkPolyData> MakeCylinderPatch(
  int nu, int nv, double r, double span, double h)
{
  std::vector<double> xyz;
  std::vector<vtkIdType> tri;
  for (int j = 0; j <= nv; ++j)
  {
    for (int i = 0; i <= nu; ++i)
    {
      const double a = span * i / nu;
      xyz.insert(xyz.end(), { r * std::cos(a), r * std::sin(a), h * j / nv });
    }
  }
  for (int j = 0; j < nv; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      const vtkIdType a = j * (nu + 1) + i, b = a + 1, c = a + nu + 1, d = c + 1;
      tri.insert(tri.end(), { a, b, d, a, d, c });
    }
  }
  return MakePolyData(xyz, tri);
}

/// A strip folded like an accordion along lines across it (developable, sharp folds).
inline vtkSmartPointer<vtkPolyData> MakeFoldedStrip(int segments, double width, double step)
{
  std::vector<double> xyz;
  std::vector<vtkIdType> tri;
  for (int i = 0; i <= segments; ++i)
  {
    const double x = i * step * std::cos(0.6);
    const double z = (i % 2) * step * std::sin(0.6);
    xyz.insert(xyz.end(), { x, 0.0, z, x, width, z });
  }
  for (int i = 0; i < segments; ++i)
  {
    const vtkIdType a = 2 * i, b = 2 * i + 1, c = 2 * i + 2, d = 2 * i + 3;
    tri.insert(tri.end(), { a, c, d, a, d, b });
  }
  return MakePolyData(xyz, tri);
}

/// A triangulated sphere.
inline vtkSmartPointer<vtkPolyData> MakeSphere(int resolution, double radius = 10.0)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(resolution);
  sphere->SetPhiResolution(resolution);
  sphere->Update();
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(sphere->GetOutput());
  mesh->GetPointData()->SetNormals(nullptr);
  return mesh;
}

/// Marching cubes (flying edges) of two blended spheres and a torus sampled on n^3 voxels.
inline vtkSmartPointer<vtkPolyData> MakeMarchingCubes(int n)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(n, n, n);
  image->SetSpacing(30.0 / (n - 1), 30.0 / (n - 1), 30.0 / (n - 1));
  image->SetOrigin(-15.0, -15.0, -15.0);
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        double p[3];
        image->GetPoint(image->ComputePointId(std::array<int, 3>{ i, j, k }.data()), p);
        const double s1 = std::hypot(p[0] - 4.0, p[1], p[2]);
        const double s2 = std::hypot(p[0] + 5.0, p[1] - 2.0, p[2]);
        const double q = std::hypot(std::hypot(p[0], p[2]) - 9.0, p[1] + 6.0);
        const double field =
          1.0 / (s1 * s1 + 1) * 40 + 1.0 / (s2 * s2 + 1) * 30 + 6.0 / (q * q + 1);
        values->SetValue(
          image->ComputePointId(std::array<int, 3>{ i, j, k }.data()), static_cast<float>(field));
      }
    }
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 1.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(contour->GetOutput());
  return mesh;
}

/// A random triangle soup over few points: many boundary and non-manifold edges, some
/// triangles with a repeated vertex.
inline vtkSmartPointer<vtkPolyData> MakeRandomSoup(int points, int triangles, unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
  std::uniform_int_distribution<vtkIdType> id(0, points - 1);
  std::vector<double> xyz(3 * points);
  for (double& x : xyz)
  {
    x = coordinate(random);
  }
  std::vector<vtkIdType> tri(3 * triangles);
  for (vtkIdType& v : tri)
  {
    v = id(random);
  }
  return MakePolyData(xyz, tri);
}

/// The same mesh with its point ids and triangle order shuffled (and each triangle's corners
/// rotated).
inline vtkSmartPointer<vtkPolyData> Shuffle(vtkPolyData* mesh, unsigned seed)
{
  std::mt19937 random(seed);
  const vtkIdType np = mesh->GetNumberOfPoints();
  std::vector<vtkIdType> newId(np);
  std::iota(newId.begin(), newId.end(), 0);
  std::shuffle(newId.begin(), newId.end(), random);
  std::vector<double> xyz(3 * np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    mesh->GetPoint(i, &xyz[3 * newId[i]]);
  }
  std::vector<std::array<vtkIdType, 3>> cells;
  vtkIdType n;
  const vtkIdType* ids;
  auto* polys = mesh->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    const int r = static_cast<int>(random() % 3);
    cells.push_back({ newId[ids[r]], newId[ids[(r + 1) % 3]], newId[ids[(r + 2) % 3]] });
  }
  std::shuffle(cells.begin(), cells.end(), random);
  std::vector<vtkIdType> tri;
  for (const auto& c : cells)
  {
    tri.insert(tri.end(), c.begin(), c.end());
  }
  return MakePolyData(xyz, tri);
}

} // namespace test
} // namespace lumen

#endif
