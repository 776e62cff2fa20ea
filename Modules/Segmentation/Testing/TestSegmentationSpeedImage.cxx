// A speed image brought from elsewhere (speed_image): its convention (a probability p as 2p - 1,
// a speed in [-1, 1] as it is), its resampling onto the volume's grid, the images it refuses,
// and on the small CT phantom a probability map made from the truth mask giving the truth.
#include "lumenError.h"
#include "lumenPhantom.h"
#include "lumenSegmentation.h"
#include "lumenSegmentationTestHelpers.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkNew.h>

#include <cmath>
#include <iostream>
#include <limits>

using namespace lumen;
using namespace lumen::segmentation;

namespace
{
/// An 8 x 8 x 8 float image of 1 mm voxels at `origin`, every voxel `value` except the first,
/// which is `first`.
vtkSmartPointer<vtkImageData> SmallImage(
  float value, float first, const std::array<double, 3>& origin = { 0.0, 0.0, 0.0 })
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(8, 8, 8);
  image->SetOrigin(origin.data());
  image->AllocateScalars(VTK_FLOAT, 1);
  float* v = static_cast<float*>(image->GetScalarPointer());
  std::fill_n(v, 512, value);
  v[0] = first;
  return image;
}

const phantom::Phantom& SmallCtPhantom()
{
  static const phantom::Phantom ph = phantom::Generate(phantom::PhantomParameters());
  return ph;
}

/// Segments the small CT phantom with the speed image in `file` (the default weights, region
/// competition) and returns the Dice against its truth mask.
double DiceWithSpeedImage(const std::filesystem::path& file)
{
  const phantom::Phantom& ph = SmallCtPhantom();
  SegmentationParameters p;
  p.Seeds = SegmentationParameters::SeedsFromJson(ph.Seeds, "seeds.json");
  p.SpeedImage = file.string();
  const SegmentationResult r = Segment(ph.Volume, p);
  const MaskComparison c = CompareMasks(r.Mask, ph.Mask);
  std::cout << file.filename() << ": " << c.ToJson().dump() << " " << r.Statistics.ToJson().dump()
            << std::endl;
  EXPECT_FALSE(r.Statistics.LeakFound);
  return c.Dice;
}

/// What ReadSpeedImage throws for `file` on `volume` (empty when it throws nothing).
std::string ReadError(const std::filesystem::path& file, vtkImageData* volume)
{
  try
  {
    ReadSpeedImage(file, volume);
  }
  catch (const Error& e)
  {
    return e.what();
  }
  return "";
}
} // namespace

TEST(SpeedImage, ProbabilityMapBecomesTwoPMinusOneAndASpeedIsKept)
{
  test::ScratchFolder scratch;
  auto volume = SmallImage(0.0f, 0.0f);
  io::WriteVolume(SmallImage(0.75f, 0.0f), scratch / "probability.nrrd");
  io::WriteVolume(SmallImage(0.5f, -0.25f), scratch / "speed.mha");
  auto probability = ReadSpeedImage(scratch / "probability.nrrd", volume);
  EXPECT_FLOAT_EQ(probability->GetScalarComponentAsFloat(0, 0, 0, 0), -1.0f);
  EXPECT_FLOAT_EQ(probability->GetScalarComponentAsFloat(3, 4, 5, 0), 0.5f);
  // A value below 0: a speed, used as it is.
  auto speed = ReadSpeedImage(scratch / "speed.mha", volume);
  EXPECT_FLOAT_EQ(speed->GetScalarComponentAsFloat(0, 0, 0, 0), -0.25f);
  EXPECT_FLOAT_EQ(speed->GetScalarComponentAsFloat(3, 4, 5, 0), 0.5f);
}

TEST(SpeedImage, OnAnotherGridItIsResampledAndOutsideItTheSpeedIsMinusOne)
{
  test::ScratchFolder scratch;
  auto volume = SmallImage(0.0f, 0.0f);
  // Half the volume along x (origin at x = 4 mm), 2 mm voxels: probability 1 everywhere.
  auto half = vtkSmartPointer<vtkImageData>::New();
  half->SetDimensions(3, 8, 8);
  half->SetSpacing(2.0, 1.0, 1.0);
  half->SetOrigin(4.0, 0.0, 0.0);
  half->AllocateScalars(VTK_FLOAT, 1);
  std::fill_n(static_cast<float*>(half->GetScalarPointer()), 3 * 64, 1.0f);
  io::WriteVolume(half, scratch / "half.nii.gz");
  auto speed = ReadSpeedImage(scratch / "half.nii.gz", volume);
  EXPECT_EQ(io::GetGeometry(speed).Size, io::GetGeometry(volume).Size);
  EXPECT_FLOAT_EQ(speed->GetScalarComponentAsFloat(1, 3, 3, 0), -1.0f);
  EXPECT_FLOAT_EQ(speed->GetScalarComponentAsFloat(5, 3, 3, 0), 1.0f);
}

TEST(SpeedImage, BadImagesAreRefusedInOneLineNamingTheFile)
{
  test::ScratchFolder scratch;
  auto volume = SmallImage(0.0f, 0.0f);
  io::WriteVolume(SmallImage(0.5f, std::numeric_limits<float>::quiet_NaN()), scratch / "nan.nrrd");
  io::WriteVolume(SmallImage(0.5f, 3.0f), scratch / "range.nrrd");
  io::WriteVolume(SmallImage(0.5f, 0.5f, { 500.0, 0.0, 0.0 }), scratch / "away.nrrd");
  const struct
  {
    const char* File;
    const char* Why;
  } cases[] = { { "missing.nrrd", "speed image" }, { "nan.nrrd", "NaN" },
    { "range.nrrd", "neither a probability map" }, { "away.nrrd", "does not overlap" } };
  for (const auto& c : cases)
  {
    const std::string message = ReadError(scratch / c.File, volume);
    EXPECT_NE(message.find(c.File), std::string::npos) << message;
    EXPECT_NE(message.find(c.Why), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(SpeedImage, IsAParameterKeyValidatedAndSaved)
{
  SegmentationParameters p;
  p.Seeds = { Seed{} };
  p.SpeedImage = "map.nrrd";
  EXPECT_NO_THROW(p.Validate());
  EXPECT_FALSE(p.UsesEdgeSpeed());
  const SegmentationParameters back = SegmentationParameters::FromJson(p.ToJson(), "test");
  EXPECT_EQ(back.SpeedImage, "map.nrrd");
  p.SpeedImage = "map.txt";
  try
  {
    p.Validate();
    ADD_FAILURE() << "a speed image Lumen cannot read was accepted";
  }
  catch (const ParameterError& e)
  {
    EXPECT_EQ(e.GetParameter(), "speed_image");
    EXPECT_NE(std::string(e.what()).find("map.txt"), std::string::npos) << e.what();
  }
}

TEST(SpeedImage, PhantomTruthAsAProbabilityMapGivesTheTruth)
{
  test::ScratchFolder scratch;
  const phantom::Phantom& ph = SmallCtPhantom();
  // The truth blurred (2 mm) with a little noise: the map a good model would give.
  io::WriteVolume(test::ProbabilityMap(ph.Mask, 2.0, 0.05), scratch / "map.nrrd");
  const double dice = DiceWithSpeedImage(scratch / "map.nrrd");
  EXPECT_GE(dice, 0.95);
}

TEST(SpeedImage, PhantomMapOnAHalfResolutionShiftedGridIsResampled)
{
  test::ScratchFolder scratch;
  const phantom::Phantom& ph = SmallCtPhantom();
  vtkSmartPointer<vtkImageData> map = test::ProbabilityMap(ph.Mask, 2.0, 0.05);
  // Twice the spacing, the origin moved by a fraction of a voxel on each axis.
  const ImageGeometry g = io::GetGeometry(map);
  vtkNew<vtkImageReslice> reslice;
  reslice->SetInputData(map);
  reslice->SetInterpolationModeToLinear();
  reslice->SetOutputSpacing(2.0 * g.Spacing[0], 2.0 * g.Spacing[1], 2.0 * g.Spacing[2]);
  reslice->SetOutputOrigin(g.Origin[0] + 1.3, g.Origin[1] - 0.7, g.Origin[2] + 2.1);
  reslice->SetOutputExtent(0, g.Size[0] / 2 - 1, 0, g.Size[1] / 2 - 1, 0, g.Size[2] / 2 - 1);
  reslice->Update();
  vtkImageData* coarse = reslice->GetOutput();
  ASSERT_NE(io::GetGeometry(coarse).Spacing, g.Spacing);
  io::WriteVolume(coarse, scratch / "coarse.mha");
  const double dice = DiceWithSpeedImage(scratch / "coarse.mha");
  EXPECT_GE(dice, 0.95);
}
