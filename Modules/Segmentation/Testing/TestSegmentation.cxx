// Segmentation on the synthetic phantom (exact truth), the parameter struct and the mask metrics.
#include "lumenError.h"
#include "lumenLog.h"
#include "lumenSegmentation.h"
#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>
#include <memory>
#include <thread>
#include <vtkNew.h>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
vtkSmartPointer<vtkImageData> Ball(const std::array<int, 3>& size, const Eigen::Vector3d& centre,
  double radius, const std::array<double, 3>& spacing = { 1.0, 1.0, 1.0 })
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(size[0], size[1], size[2]);
  image->SetSpacing(spacing[0], spacing[1], spacing[2]);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* v = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i)
      {
        const Eigen::Vector3d x(i * spacing[0], j * spacing[1], k * spacing[2]);
        *v++ = (x - centre).norm() <= radius ? 1 : 0;
      }
  return image;
}

std::string ErrorOfOrgan(SegmentationParameters& p, const std::string& organ)
{
  try
  {
    p.ApplyOrgan(organ, "--organ");
  }
  catch (const ParameterError& e)
  {
    return e.what();
  }
  return {};
}
} // namespace

TEST(SegmentationParameters, JsonRoundTripAndStrictKeys)
{
  SegmentationParameters p;
  p.ApplyPreset("itksnap-edge");
  p.Iterations = 123;
  p.Roi = std::array<int, 6>{ 1, 2, 3, 4, 5, 6 };
  p.Seeds = { Seed{ { 1.0, 2.0, 3.0 }, 4.0 } };
  p.ThresholdBands = { { -15.0, 25.0 } };
  const SegmentationParameters q = SegmentationParameters::FromJson(p.ToJson(), "test");
  EXPECT_EQ(q.ToJson(), p.ToJson());
  EXPECT_DOUBLE_EQ(q.Advection, 2.0);
  ASSERT_EQ(q.ThresholdBands.size(), 1u);
  EXPECT_DOUBLE_EQ(q.ThresholdBands[0][1], 25.0);
  Json bad = p.ToJson();
  bad["propagaton"] = 1.0;
  try
  {
    SegmentationParameters::FromJson(bad, "params.json");
    FAIL() << "an unknown key was accepted";
  }
  catch (const ParameterError& e)
  {
    EXPECT_NE(std::string(e.what()).find("propagaton"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.ApplyPreset("snake"), ParameterError);
  p.Iterations = 0;
  EXPECT_THROW(p.Validate(), ParameterError);
}

TEST(SegmentationParameters, PresetsAreTheReportsAndItkSnaps)
{
  SegmentationParameters p;
  p.ApplyPreset("report");
  EXPECT_DOUBLE_EQ(p.Propagation, 1.0);
  EXPECT_DOUBLE_EQ(p.Curvature, 0.2);
  EXPECT_DOUBLE_EQ(p.Advection, 5.0);
  p.ApplyPreset("itksnap-region");
  EXPECT_DOUBLE_EQ(p.Advection, 0.0);
  const Json file = { { "preset", "itksnap-edge" }, { "curvature", 0.5 } };
  const SegmentationParameters q = SegmentationParameters::FromJson(file, "f");
  EXPECT_DOUBLE_EQ(q.Advection, 2.0);
  EXPECT_DOUBLE_EQ(q.Curvature, 0.5);
}

TEST(CompareMasks, ShiftedBallsHaveTheExpectedOverlapAndDistances)
{
  const auto a = Ball({ 40, 40, 40 }, { 20, 20, 20 }, 10.0);
  const auto b = Ball({ 40, 40, 40 }, { 22, 20, 20 }, 10.0);
  const MaskComparison same = CompareMasks(a, a);
  EXPECT_DOUBLE_EQ(same.Dice, 1.0);
  EXPECT_DOUBLE_EQ(same.Hausdorff95Mm, 0.0);
  const MaskComparison c = CompareMasks(a, b);
  // Two unit-radius-10 balls 2 apart: overlap lens volume / ball volume ~ 0.85.
  EXPECT_NEAR(c.Dice, 0.85, 0.02);
  EXPECT_NEAR(c.Jaccard, c.Dice / (2.0 - c.Dice), 1e-12);
  EXPECT_GT(c.MeanSurfaceDistanceMm, 0.5);
  EXPECT_LE(c.Hausdorff95Mm, 2.0 + 1e-9);
  EXPECT_GE(c.Hausdorff95Mm, 1.0);
  const auto other = Ball({ 40, 40, 30 }, { 20, 20, 15 }, 10.0);
  EXPECT_THROW(CompareMasks(a, other), Error);
}

namespace
{
/// A CT-like test volume: air (-1000 HU) ball of radius 10 mm in soft tissue (+40 HU), with
/// mild deterministic noise, 1 mm voxels, non-identity origin.
vtkSmartPointer<vtkImageData> AirBall(int n = 40)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetOrigin(-5.0, 7.0, 3.0);
  image->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(image->GetScalarPointer());
  const Eigen::Vector3d c(n / 2.0, n / 2.0, n / 2.0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double noise = 15.0 * std::sin(12.9898 * i + 78.233 * j + 37.719 * k);
        *v++ =
          static_cast<short>(((Eigen::Vector3d(i, j, k) - c).norm() <= 10.0 ? -1000 : 40) + noise);
      }
  return image;
}

Seed BallCentre()
{
  return Seed{ { -5.0 + 20.0, 7.0 + 20.0, 3.0 + 20.0 }, 3.0 };
}

template <class F>
std::string ErrorOf(F&& f)
{
  try
  {
    f();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return "(no error)";
}
} // namespace

TEST(Segmentation, AirBallIsFoundByEdgeAndThresholdSpeed)
{
  const auto volume = AirBall();
  const auto truth = Ball({ 40, 40, 40 }, { 20, 20, 20 }, 10.0);
  for (const char* mode : { "edge", "threshold", "cluster" })
  {
    SegmentationParameters p;
    p.Mode = mode;
    if (p.Mode != "edge")
    {
      p.ApplyPreset("itksnap-region");
    }
    p.Seeds = { BallCentre() };
    p.RoiMargin = 3.0; // the box (seed radius + margin) is smaller than the ball: it must grow
    const SegmentationResult r = Segment(volume, p);
    truth->SetOrigin(volume->GetOrigin());
    const MaskComparison c = CompareMasks(r.Mask, truth);
    EXPECT_GE(c.Dice, 0.93) << mode;
    EXPECT_GE(r.Statistics.RoiGrowths, 1) << mode;
    if (p.Mode == "edge")
    {
      // The flood runs out of the seeds' box, and the box grows to the guessed flood's box,
      // which holds the ball with its margin.
      EXPECT_EQ(r.Statistics.RoiGrowths, 1);
      for (int a = 0; a < 3; ++a)
      {
        EXPECT_LE(r.Statistics.Roi[a], 10 - 3) << a;
        EXPECT_GE(r.Statistics.Roi[a + 3], 30 + 3) << a;
      }
      // An explicit box is not guessed: the flood runs out of it, and it grows.
      p.Roi = std::array<int, 6>{ 15, 15, 15, 25, 25, 25 };
      const SegmentationResult explicitBox = Segment(volume, p);
      EXPECT_GE(explicitBox.Statistics.RoiGrowths, 1);
      EXPECT_GE(CompareMasks(explicitBox.Mask, truth).Dice, 0.93);
      EXPECT_GE(CompareMasks(explicitBox.Mask, r.Mask).Dice, 0.99);
    }
    EXPECT_FALSE(r.Statistics.TouchesVolumeBorder) << mode;
    EXPECT_EQ(io::GetGeometry(r.LevelSet).Origin, io::GetGeometry(volume).Origin);
  }
}

// lumen sweep segments one volume from several threads, and a viewer may segment the image it
// is drawing: Segment() must only read the volume. (vtkDataArray::GetRange writes the range it
// computes into the array's information; two threads doing that at once crashed a sweep.)
TEST(Segmentation, TwoThreadsSegmentOneVolumeAlikeWithoutWritingIt)
{
  const auto volume = AirBall();
  vtkDataArray* scalars = volume->GetPointData()->GetScalars();
  const vtkMTimeType before = scalars->GetMTime();
  SegmentationParameters p;
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  p.Seeds = { BallCentre() };
  RunOptions one;
  one.Threads = 1;
  SegmentationResult results[2];
  std::thread other([&] { results[1] = Segment(volume, p, {}, one); });
  results[0] = Segment(volume, p, {}, one);
  other.join();
  EXPECT_EQ(scalars->GetMTime(), before);
  EXPECT_FALSE(
    scalars->HasInformation() && scalars->GetInformation()->Has(vtkDataArray::PER_COMPONENT()))
    << "Segment() cached a range in the input's array";
  EXPECT_EQ(CompareMasks(results[0].Mask, results[1].Mask).Dice, 1.0);
}

TEST(Segmentation, BadInputsAreClearErrors)
{
  const auto volume = AirBall();
  SegmentationParameters p;
  p.Seeds = { BallCentre() };
  p.Seeds[0].Point[0] += 100.0;
  EXPECT_NE(ErrorOf([&] { Segment(volume, p); }).find("seed 1"), std::string::npos);
  EXPECT_THROW(Segment(volume, p), ParameterError);

  p.Seeds = { Seed{ { -5.0 + 30.0, 27.0, 23.0 }, 1.0 } }; // in the tissue, where the edge is
  p.Seeds[0].Point[0] = -5.0 + 30.0;                      // 10 mm from the centre: the wall
  EXPECT_NE(ErrorOf([&] { Segment(volume, p); }).find("speed"), std::string::npos);

  p.Seeds = { BallCentre() };
  p.Iterations = 0;
  EXPECT_NE(ErrorOf([&] { Segment(volume, p); }).find("iterations"), std::string::npos);
  p.Iterations = 800;

  p.Propagation = -5.0; // the front collapses
  p.Curvature = 5.0;
  EXPECT_NE(ErrorOf([&] { Segment(volume, p); }).find("empty"), std::string::npos);
  p = SegmentationParameters();
  p.Seeds = { BallCentre() };

  vtkNew<vtkImageData> rgb;
  rgb->SetDimensions(40, 40, 40);
  rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  rgb->SetOrigin(volume->GetOrigin());
  // The messages name the parameter's JSON key (the CLI maps keys to its flags).
  const std::string colour = ErrorOf([&] { Segment(rgb, p); });
  EXPECT_NE(colour.find("parameter 'mode' = 'edge'"), std::string::npos) << colour;
  EXPECT_NE(colour.find("cluster"), std::string::npos) << colour;
  EXPECT_EQ(colour.find("--"), std::string::npos) << colour;
  EXPECT_THROW(Segment(rgb, p), ParameterError);
  p.Roi = std::array<int, 6>{ 0, 0, 0, 10, 10, 1000 };
  const std::string roi = ErrorOf([&] { Segment(volume, p); });
  EXPECT_NE(roi.find("parameter 'roi': the box exceeds the volume"), std::string::npos) << roi;
  EXPECT_EQ(roi.find("--"), std::string::npos) << roi;
  p.Roi.reset();

  vtkNew<vtkImageData> nan;
  nan->SetDimensions(40, 40, 40);
  nan->AllocateScalars(VTK_FLOAT, 1);
  nan->SetOrigin(volume->GetOrigin());
  nan->GetPointData()->GetScalars()->FillComponent(0, 1.0);
  nan->GetPointData()->GetScalars()->SetComponent(5, 0, std::nan(""));
  EXPECT_NE(ErrorOf([&] { Segment(nan, p); }).find("NaN"), std::string::npos);

  EXPECT_NE(
    ErrorOf([&] { p.ApplyPreset("fast"); }).find("unknown preset 'fast'"), std::string::npos);
}

TEST(Segmentation, FrontReachingTheVolumeBorderWarnsWithWhere)
{
  // An air cylinder along k through the whole volume: the result touches both k faces.
  auto volume = AirBall();
  auto* v = static_cast<short*>(volume->GetScalarPointer());
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
      {
        if (std::hypot(i - 20.0, j - 20.0) <= 6.0)
        {
          v[i + 40 * (j + 40 * k)] = -1000;
        }
      }
  std::vector<std::string> warnings;
  log::SetSink(
    [&](log::Level level, const std::string& message)
    {
      if (level == log::Level::Warning)
      {
        warnings.push_back(message);
      }
    });
  SegmentationParameters p;
  p.Seeds = { BallCentre() };
  const SegmentationResult r = Segment(volume, p);
  log::SetSink({});
  EXPECT_TRUE(r.Statistics.TouchesVolumeBorder);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("k-min"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("k-max"), std::string::npos) << warnings[0];
}

TEST(Segmentation, CancellationStopsTheRun)
{
  const auto volume = AirBall();
  SegmentationParameters p;
  p.Seeds = { BallCentre() };
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  int reports = 0;
  Progress progress(
    [&](double, const std::string&)
    {
      if (++reports == 3)
      {
        *cancel = true;
      }
    },
    cancel);
  EXPECT_THROW(Segment(volume, p, progress), CancelledError);
}

TEST(SegmentationParameters, ThresholdBandsAreCheckedByIndex)
{
  SegmentationParameters p;
  p.Seeds = { Seed{ { 1.0, 2.0, 3.0 }, 4.0 } };
  p.ThresholdBands = { { -15.0, 25.0 }, { 30.0, 30.0 } };
  try
  {
    p.Validate();
    FAIL() << "an empty band was accepted";
  }
  catch (const ParameterError& e)
  {
    EXPECT_NE(std::string(e.what()).find("threshold_bands[1]"), std::string::npos) << e.what();
  }
  Json bad = SegmentationParameters().ToJson();
  bad["threshold_bands"] = { { 1.0, 2.0, 3.0 } };
  EXPECT_THROW(SegmentationParameters::FromJson(bad, "params.json"), ParameterError);
}

TEST(SpeedImage, ThresholdBandsAreInsideAndTheGapBetweenThemOutside)
{
  // Gas, fat, fluid, wall, gas, fluid along x: only gas and fluid are inside.
  const double hu[] = { -1000.0, -100.0, 10.0, 40.0, -1000.0, 10.0 };
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(6, 1, 1);
  volume->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(volume->GetScalarPointer());
  for (int i = 0; i < 6; ++i)
  {
    v[i] = static_cast<short>(hu[i]);
  }
  SegmentationParameters p;
  p.Mode = "threshold";
  p.ThresholdLower = -1100.0;
  p.ThresholdUpper = -400.0;
  p.ThresholdSmoothness = 8.0;
  p.ThresholdInterfaceWidth = 0.0; // the fat voxel alone between gas and fluid; see below
  p.Seeds = { Seed{ { 0.0, 0.0, 0.0 }, 1.0 } };
  const auto gasOnly = ComputeSpeedImage(volume, p);
  p.ThresholdBands = { { -15.0, 25.0 } };
  const auto both = ComputeSpeedImage(volume, p);
  const auto* a = static_cast<const float*>(gasOnly->GetScalarPointer());
  const auto* b = static_cast<const float*>(both->GetScalarPointer());
  const bool inside[] = { true, false, true, false, true, true };
  for (int i = 0; i < 6; ++i)
  {
    EXPECT_EQ(b[i] > 0.5f, inside[i]) << "voxel " << i << " (" << hu[i] << " HU): " << b[i];
    EXPECT_EQ(a[i] > 0.5f, hu[i] < -400.0) << "voxel " << i;
  }
}

TEST(SpeedImage, PartialVolumeVoxelsBetweenGasAndFluidAreInside)
{
  // Along x at 2 mm: gas, a -200 HU voxel at the gas-fluid level, fluid, 6 mm of fat, gas, a
  // -300 HU voxel before one fluid-band voxel of a wall with fat beyond, 8 mm of fat, gas, a
  // two-voxel level (-300, -50), fluid.
  const double hu[] = { -1000, -1000, -200, 10, 10, -100, -100, -100, -1000, -1000, -300, 10, -100,
    -100, -100, -100, -1000, -1000, -300, -50, 10, 10 };
  const bool inside[] = { true, true, true, true, true, false, false, false, true, true, false,
    true, false, false, false, false, true, true, true, true, true, true };
  const int n = static_cast<int>(sizeof(hu) / sizeof(hu[0]));
  auto volume = vtkSmartPointer<vtkImageData>::New();
  volume->SetDimensions(n, 1, 1);
  volume->SetSpacing(2.0, 2.0, 2.0);
  volume->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(volume->GetScalarPointer());
  for (int i = 0; i < n; ++i)
  {
    v[i] = static_cast<short>(hu[i]);
  }
  SegmentationParameters p;
  p.Mode = "threshold";
  p.ThresholdLower = -1100.0;
  p.ThresholdUpper = -400.0;
  p.ThresholdBands = { { -15.0, 25.0 } };
  p.ThresholdSmoothness = 8.0;
  p.Seeds = { Seed{ { 0.0, 0.0, 0.0 }, 1.0 } };
  ASSERT_DOUBLE_EQ(p.ThresholdInterfaceWidth, 5.0);
  const auto sImage = ComputeSpeedImage(volume, p);
  const auto* s = static_cast<const float*>(sImage->GetScalarPointer());
  for (int i = 0; i < n; ++i)
  {
    EXPECT_TRUE(inside[i] ? s[i] > 0.5f : s[i] < 0.0f)
      << "voxel " << i << " (" << hu[i] << " HU): " << s[i];
  }
  // Off, or narrower than the two-voxel level, the level is outside.
  p.ThresholdInterfaceWidth = 3.0;
  const auto narrowImage = ComputeSpeedImage(volume, p);
  const auto* narrow = static_cast<const float*>(narrowImage->GetScalarPointer());
  EXPECT_GT(narrow[2], 0.5f);
  EXPECT_LT(narrow[18], 0.0f);
  EXPECT_LT(narrow[19], 0.0f);
  p.ThresholdInterfaceWidth = 0.0;
  const auto offImage = ComputeSpeedImage(volume, p);
  const auto* off = static_cast<const float*>(offImage->GetScalarPointer());
  EXPECT_LT(off[2], 0.0f);
  // One band alone has no interface.
  p.ThresholdInterfaceWidth = 5.0;
  p.ThresholdBands.clear();
  const auto gasImage = ComputeSpeedImage(volume, p);
  const auto* gas = static_cast<const float*>(gasImage->GetScalarPointer());
  EXPECT_LT(gas[2], 0.0f);
  p.ThresholdInterfaceWidth = -1.0;
  EXPECT_THROW(p.Validate(), ParameterError);
}

TEST(SegmentationParameters, OrgansAreValidThresholdSetsThatExplicitValuesOverride)
{
  const std::vector<std::string> organs = SegmentationParameters::OrganNames();
  EXPECT_EQ(
    organs, (std::vector<std::string>{ "esophagus", "stomach", "duodenum", "airway", "colon" }));
  for (const std::string& organ : organs)
  {
    SegmentationParameters p;
    p.Seeds = { Seed{ { 1.0, 2.0, 3.0 }, 4.0 } };
    p.ApplyOrgan(organ);
    EXPECT_NO_THROW(p.Validate()) << organ;
    EXPECT_EQ(p.Mode, "threshold") << organ;
    EXPECT_DOUBLE_EQ(p.Advection, 0.0) << organ;
    EXPECT_LE(p.ThresholdUpper, -400.0) << organ << ": the gas band must stay below fat and wall";
    EXPECT_EQ(p.Seeds.size(), 1u) << organ << ": the seeds are the user's";
    EXPECT_EQ(SegmentationParameters::FromJson(p.ToJson(), organ).ToJson(), p.ToJson());
    // In a file, the organ first and the file's own values over it.
    const Json file = { { "organ", organ }, { "curvature", 0.75 } };
    const SegmentationParameters q = SegmentationParameters::FromJson(file, "f");
    EXPECT_EQ(q.Mode, "threshold");
    EXPECT_DOUBLE_EQ(q.ThresholdUpper, p.ThresholdUpper);
    EXPECT_DOUBLE_EQ(q.Curvature, 0.75);
  }
  // Airway: lumen air only, below the lung parenchyma (-900 .. -500 HU) with its ramp.
  SegmentationParameters airway;
  airway.ApplyOrgan("airway");
  EXPECT_LE(airway.ThresholdUpper + airway.ThresholdSmoothness, -900.0);
  EXPECT_TRUE(airway.ThresholdBands.empty());
  // Stomach and duodenum: the fluid contents as a second band, above fat (-100 HU).
  for (const char* organ : { "stomach", "duodenum" })
  {
    SegmentationParameters p;
    p.ApplyOrgan(organ);
    ASSERT_EQ(p.ThresholdBands.size(), 1u) << organ;
    EXPECT_GT(p.ThresholdBands[0][0] - p.ThresholdSmoothness, -100.0) << organ;
  }
  // One organ chosen after another (the viewer's panel) is that organ alone.
  for (const std::string& first : organs)
  {
    for (const std::string& second : organs)
    {
      SegmentationParameters both;
      both.ApplyOrgan(first);
      both.ApplyOrgan(second);
      SegmentationParameters alone;
      alone.ApplyOrgan(second);
      EXPECT_EQ(both.ToJson(), alone.ToJson()) << first << " then " << second;
    }
  }
  SegmentationParameters p;
  EXPECT_NE(ErrorOfOrgan(p, "lung").find("--organ: unknown organ 'lung' (organs: esophagus"),
    std::string::npos);
  EXPECT_THROW(SegmentationParameters::FromJson(Json{ { "organ", "liver" } }, "f"), ParameterError);
}

namespace
{
/// A CT (100 x 48 x 48 voxels of 1 mm, soft tissue +40 HU) with an air tube along x (radius 5 mm,
/// x 4 .. 60) that ends at a 2 mm wall; beyond it a chamber of lung-like -800 HU (x 62 .. 96,
/// y and z 4 .. 44). With `pinhole`, a hole of radius 2 mm joins the tube to the chamber.
vtkSmartPointer<vtkImageData> TubeAndChamber(bool pinhole)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(100, 48, 48);
  image->AllocateScalars(VTK_SHORT, 1);
  auto* v = static_cast<short*>(image->GetScalarPointer());
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 100; ++i)
      {
        const double r = std::hypot(j - 24.0, k - 24.0);
        short value = 40;
        if (i >= 4 && i < 60 && r <= 5.0)
        {
          value = -1000;
        }
        else if (pinhole && i >= 60 && i < 62 && r <= 2.0)
        {
          value = -1000;
        }
        else if (i >= 62 && i <= 96 && j >= 4 && j <= 44 && k >= 4 && k <= 44)
        {
          value = -800;
        }
        *v++ = value;
      }
  return image;
}

SegmentationParameters TubeSeedInAirBand()
{
  SegmentationParameters p; // the default air band, -1200 .. -400 HU
  p.Mode = "threshold";
  p.ApplyPreset("itksnap-region");
  p.Seeds = { Seed{ { 10.0, 24.0, 24.0 }, 2.5 } };
  p.Iterations = 1500;
  return p;
}
} // namespace

TEST(SegmentationLeak, FrontThroughAPinholeIntoAChamberIsALeakAndTheTubeIsKept)
{
  const auto volume = TubeAndChamber(true);
  SegmentationParameters p = TubeSeedInAirBand();
  const SegmentationResult r = Segment(volume, p);
  ASSERT_TRUE(r.Statistics.LeakFound) << r.Statistics.ToJson().dump();
  const auto& leak = *r.Statistics.LeakFound;
  EXPECT_EQ(leak.Rule, "growth");
  const Json stats = r.Statistics.ToJson();
  EXPECT_EQ(stats["leak"]["iteration"].get<int>(), leak.Iteration);
  EXPECT_DOUBLE_EQ(stats["leak"]["volume_before"].get<double>(), leak.VolumeBeforeMl);
  EXPECT_DOUBLE_EQ(stats["leak"]["volume_after"].get<double>(), leak.VolumeAfterMl);
  // The tube holds pi 5^2 56 = 4.4 mL (4,400 voxels); the chamber 58 mL.
  EXPECT_LE(r.Statistics.VolumeMl, 5.0);
  EXPECT_GE(r.Statistics.VolumeMl, 2.0);
  long long inChamber = 0;
  const auto* m = static_cast<const unsigned char*>(r.Mask->GetScalarPointer());
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 62; i < 100; ++i)
      {
        inChamber += m[i + 100 * (j + 48 * k)];
      }
  EXPECT_LE(inChamber, 200) << "the kept front is already in the chamber";

  // Without leak detection the front fills the chamber.
  p.LeakGrowth = 0.0;
  const SegmentationResult unchecked = Segment(volume, p);
  EXPECT_FALSE(unchecked.Statistics.LeakFound);
  EXPECT_GE(unchecked.Statistics.VolumeMl, 20.0);
  // A bound on the volume catches it too, at the last check under the bound.
  p.MaximumVolumeMl = 10.0;
  const SegmentationResult bounded = Segment(volume, p);
  ASSERT_TRUE(bounded.Statistics.LeakFound);
  EXPECT_EQ(bounded.Statistics.LeakFound->Rule, "maximum_volume");
  EXPECT_LE(bounded.Statistics.VolumeMl, 10.0);
  EXPECT_GT(bounded.Statistics.LeakFound->VolumeAfterMl, 10.0);
  // on_leak "fail": an error naming what to change.
  p.OnLeak = "fail";
  EXPECT_NE(ErrorOf([&] { Segment(volume, p); }).find("maximum_volume_ml"), std::string::npos);
}

TEST(SegmentationLeak, ClosedTubeIsNoLeakAndTheWatchDoesNotChangeTheResult)
{
  const auto volume = TubeAndChamber(false);
  SegmentationParameters p = TubeSeedInAirBand();
  const SegmentationResult r = Segment(volume, p);
  EXPECT_FALSE(r.Statistics.LeakFound) << r.Statistics.ToJson().dump();
  EXPECT_TRUE(r.Statistics.ToJson()["leak"].is_null());
  EXPECT_NEAR(r.Statistics.VolumeMl, 4.4, 0.5);
  p.LeakGrowth = 0.0;
  const SegmentationResult unchecked = Segment(volume, p);
  EXPECT_EQ(unchecked.Statistics.Iterations, r.Statistics.Iterations);
  const auto* a = static_cast<const float*>(r.LevelSet->GetScalarPointer());
  const auto* b = static_cast<const float*>(unchecked.LevelSet->GetScalarPointer());
  EXPECT_TRUE(std::equal(a, a + r.LevelSet->GetNumberOfPoints(), b)) << "the level sets differ";
}
