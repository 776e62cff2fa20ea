// Surface extraction on analytic images: a sphere's level set (sub-voxel accuracy, in the
// physical frame with a non-identity direction), a torus mask (genus 1), two blobs and a seed,
// a mask with nothing in it; the quality report on broken meshes.
#include "lumenError.h"
#include "lumenPath.h"
#include "lumenSurface.h"
#include "lumenVolumeIO.h"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include <Eigen/Geometry>

#include <cmath>
#include <functional>

namespace
{
lumen::ImageGeometry RotatedGeometry(std::array<int, 3> size)
{
  lumen::ImageGeometry g;
  g.Size = size;
  g.Spacing = { 0.8, 0.9, 1.25 };
  g.Origin = { -30.0, 12.0, 5.0 };
  const Eigen::Matrix3d r =
    Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      g.Direction[static_cast<size_t>(3 * i + j)] = r(i, j);
    }
  }
  return g;
}

/// An image whose value at each voxel is f(physical point).
vtkSmartPointer<vtkImageData> Sample(
  const lumen::ImageGeometry& g, const std::function<double(const Eigen::Vector3d&)>& f, bool mask)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(g.Size[0], g.Size[1], g.Size[2]);
  lumen::io::SetGeometry(image, g);
  vtkSmartPointer<vtkDataArray> values;
  if (mask)
  {
    values = vtkSmartPointer<vtkUnsignedCharArray>::New();
  }
  else
  {
    values = vtkSmartPointer<vtkFloatArray>::New();
  }
  values->SetNumberOfTuples(static_cast<vtkIdType>(g.Size[0]) * g.Size[1] * g.Size[2]);
  vtkIdType id = 0;
  for (int k = 0; k < g.Size[2]; ++k)
  {
    for (int j = 0; j < g.Size[1]; ++j)
    {
      for (int i = 0; i < g.Size[0]; ++i)
      {
        const double v = f(g.IndexToPhysical(Eigen::Vector3d(i, j, k)));
        values->SetTuple1(id++, mask ? (v < 0.0 ? 1.0 : 0.0) : v);
      }
    }
  }
  image->GetPointData()->SetScalars(values);
  return image;
}
} // namespace

TEST(Surface, SphereLevelSetIsSubVoxelAccurateInThePhysicalFrame)
{
  const auto g = RotatedGeometry({ 64, 60, 44 });
  const Eigen::Vector3d centre = g.IndexToPhysical(Eigen::Vector3d(32, 30, 22));
  const auto sphere = [&](const Eigen::Vector3d& p) { return (p - centre).norm() - 15.0; };
  lumen::surface::SurfaceParameters parameters;
  parameters.Input = "levelset";
  parameters.SmoothingIterations = 0;
  parameters.DecimatedTriangles = 500;
  const auto result = lumen::surface::ExtractSurface(Sample(g, sphere, false), parameters);
  double worst = 0.0;
  for (vtkIdType i = 0; i < result.Mesh->GetNumberOfPoints(); ++i)
  {
    double x[3];
    result.Mesh->GetPoint(i, x);
    worst = std::max(worst, std::abs((Eigen::Vector3d(x) - centre).norm() - 15.0));
  }
  EXPECT_LT(worst, 0.1); // linear interpolation of a distance function: far below a voxel
  EXPECT_TRUE(result.Quality.Closed);
  EXPECT_TRUE(result.Quality.Manifold);
  EXPECT_EQ(result.Quality.Components, 1);
  EXPECT_EQ(result.Quality.Genus, 0);
  EXPECT_NEAR(result.Quality.SurfaceArea, 4 * M_PI * 225, 0.02 * 4 * M_PI * 225);
  ASSERT_TRUE(result.Decimated);
  EXPECT_LE(result.Decimated->GetNumberOfPolys(), 520);
  EXPECT_GE(result.Decimated->GetNumberOfPolys(), 400);
}

TEST(Surface, TorusMaskHasGenusOneAndSmoothingKeepsItsSize)
{
  const auto g = RotatedGeometry({ 80, 80, 40 });
  const Eigen::Vector3d centre = g.IndexToPhysical(Eigen::Vector3d(40, 40, 20));
  const Eigen::Matrix3d d = g.DirectionMatrix();
  const Eigen::Vector3d axis = d.col(2);
  const auto torus = [&](const Eigen::Vector3d& p)
  {
    const Eigen::Vector3d q = p - centre;
    const double h = q.dot(axis);
    const double rho = (q - h * axis).norm();
    return std::hypot(rho - 20.0, h) - 7.0;
  };
  lumen::surface::SurfaceParameters parameters;
  parameters.DecimatedTriangles = 0;
  const auto result = lumen::surface::ExtractSurface(Sample(g, torus, true), parameters);
  EXPECT_TRUE(result.Quality.Closed);
  EXPECT_EQ(result.Quality.Genus, 1);
  EXPECT_FALSE(result.Decimated);
  double mean = 0.0;
  for (vtkIdType i = 0; i < result.Mesh->GetNumberOfPoints(); ++i)
  {
    double x[3];
    result.Mesh->GetPoint(i, x);
    mean += torus(Eigen::Vector3d(x));
  }
  mean /= result.Mesh->GetNumberOfPoints();
  EXPECT_LT(std::abs(mean), 0.5); // the mask's 0.5 crossing, smoothed: no shrinkage
}

TEST(Surface, SeedChoosesTheComponentAndOthersAreReported)
{
  const auto g = RotatedGeometry({ 70, 40, 40 });
  const Eigen::Vector3d a = g.IndexToPhysical(Eigen::Vector3d(18, 20, 20));
  const Eigen::Vector3d b = g.IndexToPhysical(Eigen::Vector3d(52, 20, 20));
  const auto blobs = [&](const Eigen::Vector3d& p)
  { return std::min((p - a).norm() - 10.0, (p - b).norm() - 6.0); };
  lumen::surface::SurfaceParameters parameters;
  parameters.Seed = { b.x(), b.y(), b.z() };
  const auto result = lumen::surface::ExtractSurface(Sample(g, blobs, true), parameters);
  ASSERT_FALSE(result.Warnings.empty());
  EXPECT_NE(result.Warnings[0].find("2 surface components"), std::string::npos);
  double x[3];
  result.Mesh->GetPoint(0, x);
  EXPECT_NEAR((Eigen::Vector3d(x) - b).norm(), 6.0, 1.0);
  parameters.Seed.reset();
  const auto largest = lumen::surface::ExtractSurface(Sample(g, blobs, true), parameters);
  largest.Mesh->GetPoint(0, x);
  EXPECT_NEAR((Eigen::Vector3d(x) - a).norm(), 10.0, 1.0);
}

TEST(Surface, EmptyMaskIsAnErrorNamingTheIsoValue)
{
  const auto g = RotatedGeometry({ 10, 10, 10 });
  const auto nothing = [](const Eigen::Vector3d&) { return 1.0; };
  try
  {
    lumen::surface::ExtractSurface(Sample(g, nothing, true), {});
    FAIL();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("no lumen"), std::string::npos) << e.what();
  }
  lumen::surface::SurfaceParameters bad;
  bad.Input = "probability";
  EXPECT_THROW(bad.Validate(), lumen::ParameterError);
}

TEST(Surface, QualityReportFindsOpenAndNonManifoldMeshes)
{
  vtkNew<vtkPoints> points;
  for (const auto& p : std::vector<std::array<double, 3>>{
         { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 1 } })
  {
    points->InsertNextPoint(p.data());
  }
  vtkNew<vtkCellArray> polys;
  const vtkIdType t[4][3] = { { 0, 1, 2 }, { 0, 1, 3 }, { 0, 1, 4 }, { 2, 2, 3 } };
  for (const auto& tri : t)
  {
    polys->InsertNextCell(3, tri);
  }
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  const auto q = lumen::surface::AnalyzeSurface(mesh);
  EXPECT_FALSE(q.Closed);
  EXPECT_FALSE(q.Manifold);
  EXPECT_EQ(q.NonManifoldEdges, 1); // edge 0-1 has three triangles
  EXPECT_EQ(q.DegenerateTriangles, 1);
  EXPECT_EQ(q.Genus, -1);
  const auto problems = q.Problems();
  ASSERT_GE(problems.size(), 2u);
  EXPECT_NE(problems[0].find("open"), std::string::npos);
}

TEST(Surface, PathThroughATubeMaskFollowsItsAxis)
{
  // Surface -> path on a bent tube mask: the path stays within a fraction of a voxel of the
  // analytic axis (a quarter circle of radius 40 mm, lumen radius 6 mm).
  lumen::ImageGeometry g;
  g.Size = { 70, 70, 24 };
  g.Spacing = { 1.0, 1.0, 1.0 };
  const auto tube = [](const Eigen::Vector3d& p)
  {
    const double angle = std::atan2(p.y() - 5.0, p.x() - 5.0);
    const double clamped = std::clamp(angle, 0.1, M_PI / 2 - 0.1);
    const Eigen::Vector3d axis(5.0 + 50 * std::cos(clamped), 5.0 + 50 * std::sin(clamped), 12.0);
    return (p - axis).norm() - 6.0;
  };
  lumen::surface::SurfaceParameters sp;
  sp.DecimatedTriangles = 0;
  const auto surface = lumen::surface::ExtractSurface(Sample(g, tube, true), sp);
  EXPECT_TRUE(surface.Quality.Closed);
  lumen::path::PathParameters pp;
  pp.Start = { 5.0 + 50 * std::cos(0.3), 5.0 + 50 * std::sin(0.3), 12.0 };
  pp.End = { 5.0 + 50 * std::cos(M_PI / 2 - 0.3), 5.0 + 50 * std::sin(M_PI / 2 - 0.3), 12.0 };
  const auto path = lumen::path::ComputePath(surface.Mesh, pp);
  double worst = 0.0;
  for (vtkIdType i = 0; i < path.Path->GetNumberOfPoints(); ++i)
  {
    double x[3];
    path.Path->GetPoint(i, x);
    worst =
      std::max(worst, std::abs(std::hypot(x[0] - 5.0, x[1] - 5.0) - 50.0) + std::abs(x[2] - 12.0));
  }
  EXPECT_LT(worst, 0.5) << path.Report;
}
