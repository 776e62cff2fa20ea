// The unfolded view on a straight tube of known radius: every ray meets the wall at the radius,
// column c at the angle 360° c / columns from the frame's Normal towards its Binormal, the
// texture and the coverage overlay reach the texels, and a texel's pose looks at its wall point.
#include "lumenCoverage.h"
#include "lumenCoverageTestMeshes.h"
#include "lumenError.h"
#include "lumenRayCaster.h"
#include "lumenUnfoldedView.h"

#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMath.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using lumen::rendering::ViewPose;
using lumen::rendering::UnfoldedView;
using lumen::rendering::UnfoldedViewParameters;

namespace
{
constexpr double Length = 100.0;
constexpr double Radius = 10.0;
constexpr int Sides = 64;

vtkSmartPointer<vtkPolyData> Tube()
{
  return lumen::test::MakeTube(Length, Radius, 101, Sides);
}

/// Texture coordinates u = angle / 360° around the x axis, v = x / length.
void AddAngleTCoords(vtkPolyData* tube)
{
  vtkNew<vtkFloatArray> tcoords;
  tcoords->SetNumberOfComponents(2);
  tcoords->SetName("TCoords");
  for (vtkIdType i = 0; i < tube->GetNumberOfPoints(); ++i)
  {
    double p[3];
    tube->GetPoint(i, p);
    double u = std::atan2(p[2], p[1]) / (2 * vtkMath::Pi());
    u = u < 0 ? u + 1 : u;
    tcoords->InsertNextTuple2(u, p[0] / Length);
  }
  tube->GetPointData()->SetTCoords(tcoords);
}

/// A texture red in its left half (u < 0.5) and blue in its right.
vtkSmartPointer<vtkImageData> HalfRedHalfBlue()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(64, 4, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  for (int y = 0; y < 4; ++y)
  {
    for (int x = 0; x < 64; ++x)
    {
      auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      p[0] = x < 32 ? 255 : 0;
      p[1] = 0;
      p[2] = x < 32 ? 0 : 255;
    }
  }
  return image;
}
} // namespace

TEST(UnfoldedView, TubeHitsAtTheRadiusAndColumnsAtTheirAngle)
{
  vtkSmartPointer<vtkPolyData> tube = Tube();
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(5.0, 95.0, 1.0);
  const UnfoldedView view = lumen::rendering::ComputeUnfoldedView(tube, path);
  ASSERT_EQ(view.Columns, 360);
  ASSERT_EQ(view.Rows, 91);
  int dims[3];
  view.Image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 360);
  EXPECT_EQ(dims[1], 91);
  vtkDataArray* distance = view.Image->GetPointData()->GetArray("Distance");
  vtkDataArray* hits = view.Image->GetPointData()->GetArray("HitPoint");
  vtkDataArray* cells = view.Image->GetPointData()->GetArray("CellId");
  ASSERT_TRUE(distance && hits && cells);
  ASSERT_EQ(view.Image->GetPointData()->GetScalars()->GetNumberOfComponents(), 3);
  // The polygon's sides lie between r cos(pi / sides) and r from the axis.
  const double inner = Radius * std::cos(vtkMath::Pi() / Sides);
  for (int row = 0; row < view.Rows; ++row)
  {
    EXPECT_NEAR(view.ArcLengths[row], row * 1.0, 1e-9);
    for (int column = 0; column < view.Columns; ++column)
    {
      const vtkIdType texel = vtkIdType(row) * view.Columns + column;
      ASSERT_GE(cells->GetComponent(texel, 0), 0) << row << ", " << column;
      const double d = distance->GetComponent(texel, 0);
      EXPECT_GE(d, inner - 1e-6);
      EXPECT_LE(d, Radius + 1e-6);
      double x[3];
      hits->GetTuple(texel, x);
      EXPECT_NEAR(x[0], 5.0 + row, 1e-6); // perpendicular to the tangent
      // Normal is +y, Binormal +z: the angle from y towards z.
      double angle = vtkMath::DegreesFromRadians(std::atan2(x[2], x[1]));
      angle = angle < -1e-9 ? angle + 360.0 : angle;
      EXPECT_NEAR(angle, 360.0 * column / view.Columns, 1e-6);
    }
  }
}

TEST(UnfoldedView, TextureAndCoverageColourTheTexels)
{
  vtkSmartPointer<vtkPolyData> tube = Tube();
  AddAngleTCoords(tube);
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(5.0, 95.0, 5.0);
  vtkSmartPointer<vtkImageData> texture = HalfRedHalfBlue();
  lumen::rendering::UnfoldedViewColouring colouring;
  colouring.Texture = texture;
  const UnfoldedView view = lumen::rendering::ComputeUnfoldedView(tube, path, {}, colouring);
  vtkDataArray* rgb = view.Image->GetPointData()->GetScalars();
  // Columns 10..170 are at angles below 180° (u < 0.5: red), 190..350 above (blue).
  for (int row = 0; row < view.Rows; ++row)
  {
    for (int column : { 10, 90, 170 })
    {
      const vtkIdType texel = vtkIdType(row) * view.Columns + column;
      EXPECT_GT(rgb->GetComponent(texel, 0), 100);
      EXPECT_EQ(rgb->GetComponent(texel, 2), 0);
    }
    for (int column : { 190, 270, 350 })
    {
      const vtkIdType texel = vtkIdType(row) * view.Columns + column;
      EXPECT_EQ(rgb->GetComponent(texel, 0), 0);
      EXPECT_GT(rgb->GetComponent(texel, 2), 100);
    }
  }
  // Unseen wall is tinted red: blue texels gain red once every cell is marked unseen.
  const std::vector<unsigned char> unseen(tube->GetNumberOfCells(), 0);
  colouring.Seen = &unseen;
  const UnfoldedView tinted = lumen::rendering::ComputeUnfoldedView(tube, path, {}, colouring);
  const vtkIdType blue = 270;
  EXPECT_GT(tinted.Image->GetPointData()->GetScalars()->GetComponent(blue, 0), 100);
  const std::vector<unsigned char> wrong(3, 0);
  colouring.Seen = &wrong;
  EXPECT_THROW(lumen::rendering::ComputeUnfoldedView(tube, path, {}, colouring), lumen::Error);
}

TEST(UnfoldedView, TexelPoseLooksAtItsWallPoint)
{
  vtkSmartPointer<vtkPolyData> tube = Tube();
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(5.0, 95.0, 1.0);
  UnfoldedViewParameters parameters;
  parameters.AngleSamples = 72;
  const UnfoldedView view = lumen::rendering::ComputeUnfoldedView(tube, path, parameters);
  lumen::rendering::Coverage coverage(tube);
  vtkDataArray* cells = view.Image->GetPointData()->GetArray("CellId");
  vtkDataArray* hits = view.Image->GetPointData()->GetArray("HitPoint");
  for (const auto& [column, row] : { std::pair{ 0, 0 }, std::pair{ 17, 40 }, std::pair{ 71, 90 } })
  {
    ViewPose pose;
    ASSERT_TRUE(lumen::rendering::TexelPose(view, column, row, pose));
    const vtkIdType texel = vtkIdType(row) * view.Columns + column;
    double hit[3];
    hits->GetTuple(texel, hit);
    EXPECT_NEAR(pose.Position[0], 5.0 + row, 1e-9);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(pose.FocalPoint[k], hit[k], 1e-9);
    }
    // The wall point's triangle is in view from the pose.
    const std::vector<vtkIdType> visible = coverage.Visible(pose);
    EXPECT_TRUE(std::binary_search(
      visible.begin(), visible.end(), static_cast<vtkIdType>(cells->GetComponent(texel, 0))));
  }
  ViewPose pose;
  EXPECT_THROW(lumen::rendering::TexelPose(view, 72, 0, pose), lumen::ParameterError);
  EXPECT_THROW(lumen::rendering::TexelPose(view, 0, -1, pose), lumen::ParameterError);
  parameters.AngleSamples = 4;
  EXPECT_THROW(
    lumen::rendering::ComputeUnfoldedView(tube, path, parameters), lumen::ParameterError);
  vtkNew<vtkPolyData> noTangent;
  noTangent->SetPoints(path->GetPoints());
  EXPECT_THROW(lumen::rendering::ComputeUnfoldedView(tube, noTangent), lumen::Error);
}

TEST(UnfoldedView, PlaneCutsGiveTheSameFirstHitsAsOneRayPerTexel)
{
  // The pocket's neck takes some rays beyond twice the radius: those are cast over the whole
  // reach, the others found by cutting the wall with the row's plane.
  vtkSmartPointer<vtkPolyData> surface = lumen::test::MakePocketTube();
  vtkSmartPointer<vtkPolyData> path = lumen::test::MakeAxisPath(50.0, 70.0, 0.5, 10.0);
  const lumen::rendering::RayCaster caster(surface);
  const UnfoldedView view = lumen::rendering::ComputeUnfoldedView(caster, surface, path);
  vtkDataArray* distance = view.Image->GetPointData()->GetArray("Distance");
  int far = 0, agree = 0;
  for (int row = 0; row < view.Rows; ++row)
  {
    for (int column = 0; column < view.Columns; ++column)
    {
      const double angle = 2 * vtkMath::Pi() * column / view.Columns;
      const std::array<double, 3> o = view.Origins[row];
      const std::array<double, 3> to{ o[0], o[1] + 80.0 * std::cos(angle),
        o[2] + 80.0 * std::sin(angle) };
      double t = 0.0;
      ASSERT_GE(caster.Cast(o, to, nullptr, &t), 0);
      const double expected = 80.0 * t;
      const double got = distance->GetComponent(vtkIdType(row) * view.Columns + column, 0);
      far += expected > 20.0;
      agree += std::abs(got - expected) < 1e-6;
    }
  }
  EXPECT_GT(far, 10); // the neck's rays, beyond twice the radius
  EXPECT_EQ(agree, view.Rows * view.Columns);
}
