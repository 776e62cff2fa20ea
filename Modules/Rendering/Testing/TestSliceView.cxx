// The slice views: on volumes whose value is a known linear function of the world point, the
// resampled slice holds that function's values on the plane through the pose, for identity,
// flipped (NIfTI) and permuted direction matrices and every orientation; picking a pixel gives
// back the world point drawn there (within half a voxel), on the radiological sides; seed
// circles have radius sqrt(r^2 - d^2); the surface outline is the plane's cut of a tube and
// equals a plain vtkCutter of the whole surface; window/level presets; and a regression image
// of an axial slice of the phantom with its crosshair, seeds and outline.
#include "lumenCoverageTestMeshes.h"
#include "lumenError.h"
#include "lumenOffscreenWindow.h"
#include "lumenPhantom.h"
#include "lumenRegressionImage.h"
#include "lumenSliceView.h"
#include "lumenVolumeIO.h"

#include <gtest/gtest.h>

#include <vtkCamera.h>
#include <vtkCell.h>
#include <vtkCellArray.h>
#include <vtkCutter.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMath.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

using lumen::rendering::CameraPose;
using lumen::rendering::SliceOrientation;
using lumen::rendering::SliceView;

namespace
{

/// The test volumes' value at a world point (mm): different along every axis.
double Field(const Eigen::Vector3d& x)
{
  return 1.0 * x.x() + 10.0 * x.y() + 100.0 * x.z();
}

/// A float volume of 30 x 24 x 18 voxels (by default) with `direction` (row-major, columns the
/// index axes' directions), whose voxels hold Field at their centres.
vtkSmartPointer<vtkImageData> FieldVolume(const std::array<double, 9>& direction,
  const std::array<int, 3>& dims = { 30, 24, 18 },
  const std::array<double, 3>& spacing = { 1.5, 2.0, 2.5 },
  const std::array<double, 3>& origin = { -12.0, 7.0, -30.0 })
{
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(dims.data());
  volume->SetSpacing(spacing.data());
  volume->SetOrigin(origin.data());
  volume->SetDirectionMatrix(direction.data());
  volume->AllocateScalars(VTK_FLOAT, 1);
  auto* values = static_cast<float*>(volume->GetScalarPointer());
  for (int k = 0, n = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i, ++n)
      {
        double x[3];
        volume->TransformIndexToPhysicalPoint(i, j, k, x);
        values[n] = static_cast<float>(Field(Eigen::Vector3d(x)));
      }
    }
  }
  return volume;
}

const std::array<double, 9> Identity{ 1, 0, 0, 0, 1, 0, 0, 0, 1 };
const std::array<double, 9> Flipped{ -1, 0, 0, 0, -1, 0, 0, 0, 1 }; // as NIfTI volumes read
const std::array<double, 9> Permuted{ 0, 0, 1, 1, 0, 0, 0, -1, 0 }; // i -> P, j -> -S, k -> L

CameraPose PoseAt(const Eigen::Vector3d& position, const Eigen::Vector3d& direction)
{
  CameraPose pose;
  pose.Position = position;
  pose.Orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), direction);
  return pose;
}

/// The world point of sample (i, j) of the slice image.
Eigen::Vector3d SampleWorld(const SliceView& view, int i, int j)
{
  vtkImageData* image = view.GetSliceImage();
  const double* o = image->GetOrigin();
  const double* s = image->GetSpacing();
  const Eigen::Vector3d axis = view.GetRight().cross(view.GetUp()).cwiseAbs();
  return view.GetSlicePosition() * axis + (o[0] + i * s[0]) * view.GetRight() +
    (o[1] + j * s[1]) * view.GetUp();
}

/// The slice views' windows: one per test, on the shared display.
vtkSmartPointer<vtkRenderWindow> WindowFor(SliceView& view, int width, int height)
{
  auto window = lumen::test::NewOffscreenWindow(width, height);
  window->AddRenderer(view.GetRenderer());
  view.ResetCamera();
  window->Render();
  return window;
}

} // namespace

TEST(SliceView, TheSliceHoldsTheVolumeOnThePlaneThroughThePose)
{
  for (const auto& direction : { Identity, Flipped, Permuted })
  {
    vtkSmartPointer<vtkImageData> volume = FieldVolume(direction);
    const lumen::ImageGeometry geometry = lumen::io::GetGeometry(volume);
    const Eigen::Vector3d centre = geometry.IndexToPhysical(Eigen::Vector3d(14.5, 11.5, 8.5));
    for (SliceOrientation orientation :
      { SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal })
    {
      SliceView view(volume, orientation);
      const Eigen::Vector3d axis = view.GetRight().cross(view.GetUp()).cwiseAbs();
      // The slice follows the pose, between voxel centres too.
      const Eigen::Vector3d at = centre + Eigen::Vector3d(1.3, -2.1, 0.7);
      view.SetCameraPose(PoseAt(at, Eigen::Vector3d(1, 1, 0).normalized()));
      EXPECT_NEAR(view.GetSlicePosition(), axis.dot(at), 1e-12);
      vtkImageData* image = view.GetSliceImage();
      int dims[3];
      image->GetDimensions(dims);
      EXPECT_EQ(dims[2], 1);
      for (const auto& [i, j] : { std::pair{ 1, 1 }, std::pair{ dims[0] / 2, dims[1] / 3 },
             std::pair{ dims[0] - 2, dims[1] - 2 } })
      {
        const Eigen::Vector3d x = SampleWorld(view, i, j);
        EXPECT_NEAR(image->GetScalarComponentAsDouble(i, j, 0, 0), Field(x), 1e-2)
          << lumen::rendering::SliceOrientationName(orientation) << " sample " << i << ", " << j;
      }
      // Clamped to the volume's voxel centres along the axis.
      view.SetCameraPose(PoseAt(at + 1000.0 * axis, Eigen::Vector3d::UnitX()));
      EXPECT_NEAR(view.GetSliceRange()[1], view.GetSlicePosition(), 1e-12);
      view.SetSlicePosition(-1e6);
      EXPECT_NEAR(view.GetSliceRange()[0], view.GetSlicePosition(), 1e-12);
    }
  }
  // The grid: every in-plane sample of an axis-aligned volume is a voxel centre.
  SliceView axial(FieldVolume(Identity), SliceOrientation::Axial);
  int dims[3];
  axial.GetSliceImage()->GetDimensions(dims);
  EXPECT_EQ(dims[0], 30);
  EXPECT_EQ(dims[1], 24);
  EXPECT_DOUBLE_EQ(axial.GetSliceSpacing(), 2.5);
}

TEST(SliceView, TheOverlayIsResampledOnTheSlicesGrid)
{
  // An overlay on its own grid (coarser, shifted, flipped as NIfTI) holds Field too: resampled
  // on the slice's grid, it agrees with the world point of every sample inside its box.
  SliceView view(FieldVolume(Identity), SliceOrientation::Coronal);
  vtkSmartPointer<vtkImageData> overlay =
    FieldVolume(Flipped, { 12, 10, 9 }, { 2.0, 2.5, 3.0 }, { 8.0, 12.0, -20.0 });
  const lumen::ImageGeometry box = lumen::io::GetGeometry(overlay);
  view.SetOverlay(overlay, 0.5);
  view.SetCameraPose(
    PoseAt(box.IndexToPhysical(Eigen::Vector3d(5.5, 4.3, 4.0)), Eigen::Vector3d::UnitX()));
  vtkImageData* image = view.GetOverlayImage();
  ASSERT_NE(image, nullptr);
  int dims[3];
  image->GetDimensions(dims);
  int inside = 0;
  for (int j = 0; j < dims[1]; ++j)
  {
    for (int i = 0; i < dims[0]; ++i)
    {
      const Eigen::Vector3d x = SampleWorld(view, i, j);
      const Eigen::Vector3d index = box.PhysicalToIndex(x);
      if ((index.array() >= 0.0).all() && (index.array() <= Eigen::Array3d(11, 9, 8)).all())
      {
        ++inside;
        EXPECT_NEAR(image->GetScalarComponentAsDouble(i, j, 0, 0), Field(x), 1e-2)
          << i << ", " << j;
      }
    }
  }
  EXPECT_GT(inside, 50);
  view.SetOverlay(nullptr);
  EXPECT_EQ(view.GetOverlayImage(), nullptr);
}

TEST(SliceView, PickGivesBackTheWorldPointOnTheRadiologicalSides)
{
  for (const auto& direction : { Identity, Flipped })
  {
    vtkSmartPointer<vtkImageData> volume = FieldVolume(direction);
    const lumen::ImageGeometry geometry = lumen::io::GetGeometry(volume);
    for (SliceOrientation orientation :
      { SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal })
    {
      SliceView view(volume, orientation);
      auto window = WindowFor(view, 300, 200);
      vtkRenderer* renderer = view.GetRenderer();
      view.SetCameraPose(PoseAt(
        geometry.IndexToPhysical(Eigen::Vector3d(10.2, 13.7, 5.4)), Eigen::Vector3d::UnitZ()));
      window->Render();
      const Eigen::Vector3d axis = view.GetRight().cross(view.GetUp()).cwiseAbs();
      for (const Eigen::Vector3d& index : { Eigen::Vector3d(3, 4, 2),
             Eigen::Vector3d(20.5, 11.25, 9.75), Eigen::Vector3d(28, 22, 16) })
      {
        Eigen::Vector3d world = geometry.IndexToPhysical(index);
        world += (view.GetSlicePosition() - axis.dot(world)) * axis; // onto the slice
        renderer->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
        renderer->WorldToDisplay();
        const double* display = renderer->GetDisplayPoint();
        const auto picked = view.Pick(
          static_cast<int>(std::lround(display[0])), static_cast<int>(std::lround(display[1])));
        ASSERT_TRUE(picked.has_value()) << index.transpose();
        EXPECT_NEAR(axis.dot(*picked), view.GetSlicePosition(), 1e-9);
        EXPECT_LT((*picked - world).norm(), 0.5 * 1.5) << index.transpose(); // half a voxel
      }
      // The picture's right and top: the patient's left (axial, coronal) or posterior
      // (sagittal), and anterior (axial) or the head.
      const auto middle = view.Pick(150, 100);
      const auto right = view.Pick(170, 100);
      const auto top = view.Pick(150, 120);
      ASSERT_TRUE(middle && right && top);
      const Eigen::Vector3d toRight = *right - *middle, toTop = *top - *middle;
      if (orientation == SliceOrientation::Sagittal)
      {
        EXPECT_GT(toRight.y(), 0.0); // posterior on the right: anterior on the left
      }
      else
      {
        EXPECT_GT(toRight.x(), 0.0); // the patient's left on the right
      }
      if (orientation == SliceOrientation::Axial)
      {
        EXPECT_LT(toTop.y(), 0.0); // anterior up
      }
      else
      {
        EXPECT_GT(toTop.z(), 0.0); // the head up
      }
      // Outside the volume: nothing. The slice fits the window, so its corner pixel is beyond
      // the volume along the wider side.
      EXPECT_FALSE(view.Pick(0, 0).has_value());
      EXPECT_FALSE(view.Pick(299, 199).has_value());
    }
  }
  // Known pixels: the window's centre is the slice's centre, and a pixel is 48 mm (the taller
  // side: 24 voxels of 2 mm) over 200 rows. Axial, so right is +L and up is -P.
  {
    SliceView view(FieldVolume(Identity), SliceOrientation::Axial);
    auto window = WindowFor(view, 300, 200);
    const double z = view.GetSlicePosition();
    const Eigen::Vector3d centre(-12.0 + 0.5 * 29 * 1.5, 7.0 + 0.5 * 23 * 2.0, z);
    const auto middle = view.Pick(150, 100);
    const auto right = view.Pick(170, 100);
    const auto up = view.Pick(150, 110);
    ASSERT_TRUE(middle && right && up);
    EXPECT_LT((*middle - centre).norm(), 1e-9);
    EXPECT_LT((*right - (centre + Eigen::Vector3d(20 * 0.24, 0.0, 0.0))).norm(), 1e-9);
    EXPECT_LT((*up - (centre - Eigen::Vector3d(0.0, 10 * 0.24, 0.0))).norm(), 1e-9);
  }
  // No window: nothing to pick in.
  SliceView alone(FieldVolume(Identity), SliceOrientation::Axial);
  EXPECT_FALSE(alone.Pick(10, 10).has_value());
}

TEST(SliceView, SeedCirclesHaveTheRadiusOfTheSpheresCut)
{
  SliceView view(FieldVolume(Identity), SliceOrientation::Coronal);
  const Eigen::Vector3d centre(5.0, 20.0, -8.0);
  const double r = 10.0;
  view.SetSeeds({ { centre, r }, { Eigen::Vector3d(0, 50, 0), 3.0 } });
  for (double d : { 0.0, 3.0, -6.0, 9.5 })
  {
    view.SetSlicePosition(centre.y() + d);
    vtkPolyData* circles = view.GetSeedOutlines();
    ASSERT_EQ(circles->GetNumberOfLines(), 1) << d; // the far seed is not cut
    const double expected = std::sqrt(r * r - d * d);
    for (vtkIdType i = 0; i < circles->GetNumberOfPoints(); ++i)
    {
      const Eigen::Vector3d p(circles->GetPoint(i));
      EXPECT_NEAR(p.y(), centre.y() + d, 1e-9); // on the slice
      EXPECT_NEAR(std::hypot(p.x() - centre.x(), p.z() - centre.z()), expected, 1e-9) << d;
    }
  }
  view.SetSlicePosition(centre.y() + 10.5);
  EXPECT_EQ(view.GetSeedOutlines()->GetNumberOfLines(), 0);
  EXPECT_THROW(view.SetSeeds({ { centre, 0.0 } }), lumen::ParameterError);
  // Points: a cross where they lie within the marker size of the slice.
  view.SetMarkerSize(4.0);
  view.SetSlicePosition(20.0);
  view.SetPoints({ Eigen::Vector3d(1, 23.9, 2), Eigen::Vector3d(1, 24.1, 2) });
  ASSERT_EQ(view.GetPointMarkers()->GetNumberOfLines(), 2); // the first point's two strokes
  double bounds[6];
  view.GetPointMarkers()->GetBounds(bounds);
  EXPECT_NEAR(0.5 * (bounds[0] + bounds[1]), 1.0, 1e-9);
  EXPECT_NEAR(0.5 * (bounds[4] + bounds[5]), 2.0, 1e-9);
  EXPECT_NEAR(bounds[1] - bounds[0], 4.0, 1e-9);
  EXPECT_NEAR(bounds[2], 20.0, 1e-9);
}

TEST(SliceView, CrosshairAndCameraLineAtThePose)
{
  SliceView view(FieldVolume(Identity), SliceOrientation::Axial);
  view.SetCameraLineLength(20.0);
  view.SetCrosshairGap(3.0);
  const Eigen::Vector3d at(2.0, 15.0, -10.0);
  // Looking along +x, 60 degrees out of the slice toward +z: the line is 20 cos 60 = 10 long.
  const Eigen::Vector3d direction(std::cos(M_PI / 3), 0.0, std::sin(M_PI / 3));
  view.SetCameraPose(PoseAt(at, direction));
  vtkPolyData* line = view.GetCameraLine();
  ASSERT_GE(line->GetNumberOfPoints(), 2);
  const Eigen::Vector3d from(line->GetPoint(0)), to(line->GetPoint(1));
  EXPECT_LT((from - at).norm(), 1e-9);
  EXPECT_LT((to - (at + Eigen::Vector3d(10.0, 0.0, 0.0))).norm(), 1e-9);
  // The crosshair: four strokes through the pose, stopping 3 mm short of it.
  vtkPolyData* cross = view.GetCrosshair();
  ASSERT_EQ(cross->GetNumberOfLines(), 4);
  double nearest = 1e9;
  for (vtkIdType i = 0; i < cross->GetNumberOfPoints(); ++i)
  {
    const Eigen::Vector3d p(cross->GetPoint(i));
    EXPECT_NEAR(p.z(), -10.0, 1e-9);
    EXPECT_TRUE(std::abs(p.x() - at.x()) < 1e-9 || std::abs(p.y() - at.y()) < 1e-9);
    nearest = std::min(nearest, (p - at).norm());
  }
  EXPECT_NEAR(nearest, 3.0, 1e-9);
  // Looking straight through the slice: a small circle instead of a line.
  view.SetCameraPose(PoseAt(at, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(view.GetCameraLine()->GetNumberOfLines(), 1);
  EXPECT_GT(view.GetCameraLine()->GetNumberOfPoints(), 10);
  EXPECT_THROW(view.SetCameraLineLength(0.0), lumen::ParameterError);
  EXPECT_THROW(view.SetCrosshairGap(-1.0), lumen::ParameterError);
}

TEST(SliceView, SurfaceOutlineIsThePlanesCutOfTheSurface)
{
  constexpr double Radius = 10.0;
  constexpr int Sides = 64;
  vtkSmartPointer<vtkPolyData> tube = lumen::test::MakeTube(100.0, Radius, 101, Sides);
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(60, 16, 16);
  volume->SetSpacing(2.0, 2.0, 2.0);
  volume->SetOrigin(-10.0, -15.0, -15.0);
  volume->AllocateScalars(VTK_SHORT, 1);
  // Across the tube (sagittal, x constant): a circle of the tube's radius.
  SliceView sagittal(volume, SliceOrientation::Sagittal);
  sagittal.SetSurface(tube);
  sagittal.SetSlicePosition(37.3);
  vtkPolyData* circle = sagittal.GetSurfaceOutline();
  ASSERT_GT(circle->GetNumberOfPoints(), Sides / 2);
  const double inner = Radius * std::cos(M_PI / Sides) - 1e-4;
  for (vtkIdType i = 0; i < circle->GetNumberOfPoints(); ++i)
  {
    const Eigen::Vector3d p(circle->GetPoint(i));
    EXPECT_NEAR(p.x(), 37.3, 1e-4);
    EXPECT_LE(std::hypot(p.y(), p.z()), Radius + 1e-4);
    EXPECT_GE(std::hypot(p.y(), p.z()), inner);
  }
  // Along it (axial, z constant): the two lines y = +-sqrt(r^2 - z^2), and the same cut as a
  // plain vtkCutter of the whole surface at every slice.
  SliceView axial(volume, SliceOrientation::Axial);
  axial.SetSurface(tube);
  for (double z : { -9.0, -3.3, 0.0, 4.9, 8.75 })
  {
    axial.SetSlicePosition(z);
    vtkPolyData* lines = axial.GetSurfaceOutline();
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(0.0, 0.0, z);
    plane->SetNormal(0.0, 0.0, 1.0);
    vtkNew<vtkCutter> whole;
    whole->SetInputData(tube);
    whole->SetCutFunction(plane);
    whole->Update();
    ASSERT_GT(lines->GetNumberOfCells(), 0) << z;
    EXPECT_EQ(lines->GetNumberOfCells(), whole->GetOutput()->GetNumberOfCells()) << z;
    double length = 0.0, wholeLength = 0.0;
    for (auto [mesh, sum] :
      { std::pair{ lines, &length }, std::pair{ whole->GetOutput(), &wholeLength } })
    {
      for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
      {
        double a[3], b[3];
        mesh->GetPoint(mesh->GetCell(c)->GetPointId(0), a);
        mesh->GetPoint(mesh->GetCell(c)->GetPointId(1), b);
        *sum += std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
      }
    }
    EXPECT_NEAR(length, wholeLength, 1e-6) << z;
    const double expected = std::sqrt(Radius * Radius - z * z);
    for (vtkIdType i = 0; i < lines->GetNumberOfPoints(); ++i)
    {
      const Eigen::Vector3d p(lines->GetPoint(i));
      if (p.x() > 1e-3 && p.x() < 100.0 - 1e-3) // not on the end caps
      {
        EXPECT_NEAR(std::abs(p.y()), expected, 0.1) << z;
      }
    }
  }
  axial.SetSurface(nullptr);
  EXPECT_EQ(axial.GetSurfaceOutline(), nullptr);
  EXPECT_THROW(axial.SetSurface(vtkNew<vtkPolyData>()), lumen::Error);
}

TEST(SliceView, WindowLevelPresetsAndBadInput)
{
  using lumen::rendering::WindowLevelPreset;
  EXPECT_EQ(WindowLevelPreset("lung").Window, 1500.0);
  EXPECT_EQ(WindowLevelPreset("lung").Level, -600.0);
  EXPECT_EQ(WindowLevelPreset("soft-tissue").Window, 400.0);
  EXPECT_EQ(WindowLevelPreset("soft-tissue").Level, 40.0);
  EXPECT_EQ(WindowLevelPreset("bone").Window, 1800.0);
  EXPECT_EQ(WindowLevelPreset("bone").Level, 400.0);
  vtkSmartPointer<vtkImageData> volume = FieldVolume(Identity);
  const double* range = volume->GetScalarRange();
  EXPECT_DOUBLE_EQ(WindowLevelPreset("auto", volume).Window, range[1] - range[0]);
  EXPECT_DOUBLE_EQ(WindowLevelPreset("auto", volume).Level, 0.5 * (range[0] + range[1]));
  try
  {
    WindowLevelPreset("liver", nullptr, "preset");
    FAIL() << "an unknown preset was accepted";
  }
  catch (const lumen::ParameterError& e)
  {
    EXPECT_EQ(e.GetParameter(), "preset");
    EXPECT_NE(std::string(e.what()).find("lung, soft-tissue, bone, auto"), std::string::npos);
  }
  EXPECT_THROW(WindowLevelPreset("auto"), lumen::ParameterError);
  EXPECT_EQ(lumen::rendering::WindowLevelPresetNames().size(), 4u);

  // A grey volume takes the window; one that is no CT (floats here) starts at its range, a CT
  // (signed integers with air) at soft tissue.
  SliceView grey(volume, SliceOrientation::Axial);
  EXPECT_DOUBLE_EQ(grey.GetWindowLevel().Window, range[1] - range[0]);
  auto ct = vtkSmartPointer<vtkImageData>::New();
  ct->SetDimensions(8, 8, 8);
  ct->AllocateScalars(VTK_SHORT, 1);
  std::fill_n(static_cast<short*>(ct->GetScalarPointer()), 512, short(40));
  static_cast<short*>(ct->GetScalarPointer())[17] = -1000;
  EXPECT_EQ(SliceView(ct, SliceOrientation::Axial).GetWindowLevel().Window, 400.0);
  EXPECT_EQ(SliceView(ct, SliceOrientation::Axial).GetWindowLevel().Level, 40.0);
  grey.SetWindowLevel(WindowLevelPreset("lung"));
  EXPECT_EQ(grey.GetWindowLevel().Window, 1500.0);
  EXPECT_EQ(grey.GetWindowLevel().Level, -600.0);
  EXPECT_THROW(grey.SetWindowLevel({ 0.0, 10.0 }), lumen::ParameterError);
  // A colour volume is shown as its colours: the window does not change.
  auto rgb = vtkSmartPointer<vtkImageData>::New();
  rgb->SetDimensions(8, 8, 8);
  rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  SliceView colour(rgb, SliceOrientation::Sagittal);
  EXPECT_TRUE(colour.IsColour());
  colour.SetWindowLevel(WindowLevelPreset("bone"));
  EXPECT_EQ(colour.GetWindowLevel().Window, 255.0);
  EXPECT_EQ(colour.GetWindowLevel().Level, 127.5);
  EXPECT_EQ(colour.GetSliceImage()->GetNumberOfScalarComponents(), 3);
  // Empty volumes are an error.
  EXPECT_THROW(SliceView(nullptr, SliceOrientation::Axial), lumen::Error);
  EXPECT_THROW(SliceView(vtkNew<vtkImageData>(), SliceOrientation::Axial), lumen::Error);
  // The overlay: one more prop, removed again; its opacity is checked.
  const int props = grey.GetRenderer()->GetViewProps()->GetNumberOfItems();
  grey.SetOverlay(volume, 0.5);
  EXPECT_EQ(grey.GetRenderer()->GetViewProps()->GetNumberOfItems(), props + 1);
  grey.SetOverlay(nullptr);
  EXPECT_EQ(grey.GetRenderer()->GetViewProps()->GetNumberOfItems(), props);
  EXPECT_THROW(grey.SetOverlay(volume, 1.5), lumen::ParameterError);
}

TEST(SliceView, PhantomAxialSliceMatchesItsBaseline)
{
  // The small phantom's CT, an axial slice through its centreline a tenth of the way along (the
  // esophagus) with the endoscope looking along it, the seeds, the path's ends, the lumen's outline
  // (the truth mask's iso-surface) and the mask as an overlay.
  lumen::phantom::PhantomParameters parameters;
  const lumen::phantom::Phantom phantom = lumen::phantom::Generate(parameters);
  vtkPolyData* centreline = phantom.Centerline;
  const vtkIdType i = centreline->GetNumberOfPoints() / 10;
  const Eigen::Vector3d at(centreline->GetPoint(i));
  const Eigen::Vector3d ahead(centreline->GetPoint(i + 3));
  SliceView view(phantom.Volume, SliceOrientation::Axial);
  std::vector<std::pair<Eigen::Vector3d, double>> seeds;
  for (const auto& seed : phantom.Seeds["seeds"])
  {
    const auto p = seed["point"].get<std::array<double, 3>>();
    seeds.emplace_back(Eigen::Vector3d(p[0], p[1], p[2]), seed["radius"].get<double>());
  }
  view.SetSeeds(seeds);
  view.SetPoints({ at + Eigen::Vector3d(6.0, 0.0, 0.0) });
  vtkNew<vtkFlyingEdges3D> surface;
  surface->SetInputData(phantom.Mask);
  surface->SetValue(0, 0.5);
  surface->Update();
  view.SetSurface(surface->GetOutput());
  view.SetOverlay(phantom.Mask, 0.3);
  view.SetWindowLevel(lumen::rendering::WindowLevelPreset("lung"));
  auto window = WindowFor(view, 200, 200);
  view.SetCameraLineLength(30.0);
  view.SetCameraPose(PoseAt(at, (ahead - at).normalized() + Eigen::Vector3d(1.5, 0.0, 0.0)));
  window->Render();
  EXPECT_NEAR(view.GetSlicePosition(), at.z(), 1e-9);
  const std::string baseline = std::string(LUMEN_BASELINE_DIR) + "/SliceView-axial.png";
  if (std::getenv("LUMEN_REGENERATE_BASELINES"))
  {
    lumen::test::WriteWindowPng(window, baseline);
    std::cout << "wrote baseline " << baseline << "\n";
  }
  ASSERT_TRUE(std::filesystem::exists(baseline))
    << baseline << " is missing: regenerate it with LUMEN_REGENERATE_BASELINES=1";
  EXPECT_EQ(lumen::test::CompareWithBaseline(window, baseline), vtkTesting::PASSED);
  // The comparison can fail: 80 mm further down is another picture.
  view.SetSlicePosition(at.z() - 80.0);
  window->Render();
  EXPECT_EQ(lumen::test::CompareWithBaseline(window, baseline), vtkTesting::FAILED);
}
