// Volumes: the ITK->VTK hand-over with an oblique direction, file format round trips, 2D image
// stacks, DICOM series (written here with GDCM, and the real chest CT when present) and the
// errors for damaged or ambiguous input.
#include "lumenError.h"
#include "lumenITKVTKBridge.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <itkGDCMImageIO.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>

#include <vtkBMPWriter.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <fstream>

using lumen::test::ScratchFolder;

namespace
{
/// An oblique rotation (30 degrees about (1, 2, 3)).
Eigen::Matrix3d Oblique()
{
  return Eigen::AngleAxisd(M_PI / 6.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
}

template <class TImage>
void SetObliqueFrame(TImage* image)
{
  typename TImage::SpacingType spacing;
  spacing[0] = 0.7;
  spacing[1] = 0.85;
  spacing[2] = 2.5;
  typename TImage::PointType origin;
  origin[0] = -100.5;
  origin[1] = 20.25;
  origin[2] = 33.0;
  typename TImage::DirectionType direction;
  const Eigen::Matrix3d d = Oblique();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      direction(r, c) = d(r, c);
    }
  }
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
}

/// A float volume with an oblique frame and a value that depends on every index.
vtkSmartPointer<vtkImageData> MakeVolume(int type, int components = 1)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(6, 5, 4);
  image->SetSpacing(0.7, 0.85, 2.5);
  image->SetOrigin(-100.5, 20.25, 33.0);
  const Eigen::Matrix3d d = Oblique();
  double elements[9];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      elements[3 * r + c] = d(r, c);
    }
  }
  image->SetDirectionMatrix(elements);
  image->AllocateScalars(type, components);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      const double value = type == VTK_FLOAT ? (i * 1.25 - 40.5) : ((i * 7 + c * 50) % 250);
      scalars->SetComponent(i, c, value);
    }
  }
  return image;
}

void ExpectSameVolume(vtkImageData* a, vtkImageData* b, double directionTolerance = 1e-9)
{
  int da[3];
  int db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  ASSERT_EQ(da[0], db[0]);
  ASSERT_EQ(da[1], db[1]);
  ASSERT_EQ(da[2], db[2]);
  EXPECT_EQ(a->GetScalarType(), b->GetScalarType());
  ASSERT_EQ(a->GetNumberOfScalarComponents(), b->GetNumberOfScalarComponents());
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(a->GetSpacing()[i], b->GetSpacing()[i], 1e-5);
    EXPECT_NEAR(a->GetOrigin()[i], b->GetOrigin()[i], 1e-4);
  }
  for (int i = 0; i < 9; ++i)
  {
    EXPECT_NEAR(a->GetDirectionMatrix()->GetData()[i], b->GetDirectionMatrix()->GetData()[i],
      directionTolerance)
      << "direction element " << i;
  }
  vtkDataArray* sa = a->GetPointData()->GetScalars();
  vtkDataArray* sb = b->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < sa->GetNumberOfValues(); ++i)
  {
    ASSERT_EQ(sa->GetVariantValue(i).ToDouble(), sb->GetVariantValue(i).ToDouble()) << i;
  }
}

void WriteBytes(const std::filesystem::path& path, const std::string& bytes)
{
  std::ofstream stream(path, std::ios::binary);
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
} // namespace

TEST(ITKVTKBridge, DirectionOriginAndValuesSurviveBothWays)
{
  using ImageType = itk::Image<short, 3>;
  auto image = ImageType::New();
  ImageType::RegionType region;
  region.SetSize({ { 6, 5, 4 } });
  image->SetRegions(region);
  SetObliqueFrame(image.GetPointer());
  image->Allocate();
  short value = -300;
  for (itk::SizeValueType i = 0; i < region.GetNumberOfPixels(); ++i)
  {
    image->GetBufferPointer()[i] = value;
    value = static_cast<short>(value + 17);
  }

  auto vtkImage = lumen::io::ITKToVTK(image.GetPointer());
  ASSERT_EQ(vtkImage->GetScalarType(), VTK_SHORT);
  for (const ImageType::IndexType index : { ImageType::IndexType{ { 0, 0, 0 } },
         ImageType::IndexType{ { 5, 0, 0 } }, ImageType::IndexType{ { 0, 4, 0 } },
         ImageType::IndexType{ { 2, 3, 3 } }, ImageType::IndexType{ { 5, 4, 3 } } })
  {
    ImageType::PointType itkPoint;
    image->TransformIndexToPhysicalPoint(index, itkPoint);
    double vtkPoint[3];
    vtkImage->TransformIndexToPhysicalPoint(
      static_cast<int>(index[0]), static_cast<int>(index[1]), static_cast<int>(index[2]), vtkPoint);
    const Eigen::Vector3d viaGeometry = lumen::io::GetGeometry(vtkImage).IndexToPhysical(
      Eigen::Vector3d(index[0], index[1], index[2]));
    for (int i = 0; i < 3; ++i)
    {
      EXPECT_NEAR(itkPoint[i], vtkPoint[i], 1e-9) << index;
      EXPECT_NEAR(itkPoint[i], viaGeometry[i], 1e-9) << index;
    }
    EXPECT_EQ(image->GetPixel(index),
      vtkImage->GetScalarComponentAsDouble(
        static_cast<int>(index[0]), static_cast<int>(index[1]), static_cast<int>(index[2]), 0));
  }

  auto back = lumen::io::VTKToITK<short>(vtkImage);
  EXPECT_EQ(back->GetLargestPossibleRegion().GetSize(), region.GetSize());
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(back->GetOrigin()[i], image->GetOrigin()[i], 1e-12);
    EXPECT_NEAR(back->GetSpacing()[i], image->GetSpacing()[i], 1e-12);
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_NEAR(back->GetDirection()(i, j), image->GetDirection()(i, j), 1e-12);
    }
  }
  EXPECT_TRUE(std::equal(image->GetBufferPointer(),
    image->GetBufferPointer() + region.GetNumberOfPixels(), back->GetBufferPointer()));

  // A sub-region keeps its place in space: its first voxel is where it was in the whole image.
  ImageType::RegionType sub;
  sub.SetIndex({ { 2, 1, 1 } });
  sub.SetSize({ { 2, 2, 2 } });
  auto cropped = ImageType::New();
  cropped->CopyInformation(image);
  cropped->SetRegions(sub);
  cropped->Allocate();
  auto croppedVTK = lumen::io::ITKToVTK(cropped.GetPointer());
  ImageType::PointType expected;
  image->TransformIndexToPhysicalPoint(sub.GetIndex(), expected);
  double first[3];
  croppedVTK->TransformIndexToPhysicalPoint(0, 0, 0, first);
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(first[i], expected[i], 1e-9);
  }

  // No silent conversion: a short image is not a float image.
  EXPECT_THROW(lumen::io::VTKToITK<float>(vtkImage), lumen::Error);
}

TEST(ITKVTKBridge, ColourAndVectorImages)
{
  auto rgb = MakeVolume(VTK_UNSIGNED_CHAR, 3);
  auto itkRGB = lumen::io::VTKToITK<itk::RGBPixel<unsigned char>>(rgb);
  const itk::Image<itk::RGBPixel<unsigned char>, 3>::IndexType index{ { 3, 2, 1 } };
  EXPECT_EQ(itkRGB->GetPixel(index)[1], rgb->GetScalarComponentAsDouble(3, 2, 1, 1));
  auto again = lumen::io::ITKToVTK(itkRGB.GetPointer());
  ExpectSameVolume(rgb, again);

  auto vector = lumen::io::VTKToITKVector<unsigned char>(rgb);
  EXPECT_EQ(vector->GetNumberOfComponentsPerPixel(), 3u);
  ExpectSameVolume(rgb, lumen::io::ITKToVTK(vector.GetPointer()));
}

class VolumeRoundTrip : public ::testing::TestWithParam<const char*>
{
};

TEST_P(VolumeRoundTrip, KeepsValuesOriginSpacingAndDirection)
{
  ScratchFolder scratch;
  const std::string ext = GetParam();
  // NIfTI stores the direction as a float quaternion.
  const double tolerance = ext.rfind(".nii", 0) == 0 ? 1e-6 : 1e-9;
  for (int type : { VTK_FLOAT, VTK_SHORT, VTK_UNSIGNED_CHAR, VTK_INT, VTK_DOUBLE })
  {
    auto volume = MakeVolume(type);
    const auto path = scratch / ("volume-" + std::to_string(type) + ext);
    lumen::io::WriteVolume(volume, path);
    auto back = lumen::io::ReadVolume(path);
    SCOPED_TRACE(path.filename().string());
    ExpectSameVolume(volume, back, tolerance);
  }
  auto colour = MakeVolume(VTK_UNSIGNED_CHAR, 3);
  lumen::io::WriteVolume(colour, scratch / ("colour" + ext));
  ExpectSameVolume(colour, lumen::io::ReadVolume(scratch / ("colour" + ext)), tolerance);
  // Nothing left over from staging; .mhd and .nhdr have their data file beside them.
  const size_t perVolume = (ext == ".mhd" || ext == ".nhdr") ? 2 : 1;
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 6 * perVolume);
}

INSTANTIATE_TEST_SUITE_P(Formats, VolumeRoundTrip,
  ::testing::Values(".nrrd", ".nhdr", ".mha", ".mhd", ".nii", ".nii.gz"),
  [](const ::testing::TestParamInfo<const char*>& info)
  {
    std::string name = info.param + 1;
    std::replace(name.begin(), name.end(), '.', '_');
    return name;
  });

TEST(VolumeIO, UnknownExtensionIsRefusedBeforeWriting)
{
  ScratchFolder scratch;
  try
  {
    lumen::io::WriteVolume(MakeVolume(VTK_SHORT), scratch / "volume.xyz");
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("volume.xyz"), std::string::npos) << e.what();
  }
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 0u);
  EXPECT_THROW(lumen::io::ReadVolume(scratch / "missing.nrrd"), lumen::Error);
  EXPECT_TRUE(lumen::io::IsVolumePath("a.nii.gz"));
  EXPECT_FALSE(lumen::io::IsVolumePath("a.vtp"));
}

class VolumeDamaged : public ::testing::TestWithParam<const char*>
{
};

TEST_P(VolumeDamaged, GarbageAndTruncatedFilesGiveOneClearError)
{
  ScratchFolder scratch;
  const std::string ext = GetParam();
  WriteBytes(scratch / ("garbage" + ext), "this is not an image\n\x01\x02\x03\x04 and more text");
  const auto good = scratch / ("good" + ext);
  auto volume = MakeVolume(VTK_FLOAT);
  lumen::io::WriteVolume(volume, good);
  const std::string bytes = lumen::test::ReadFileText(good);
  WriteBytes(scratch / ("truncated" + ext), bytes.substr(0, bytes.size() * 2 / 3));
  for (const char* name : { "garbage", "truncated" })
  {
    const auto path = scratch / (name + ext);
    ::testing::internal::CaptureStderr();
    try
    {
      lumen::io::ReadVolume(path);
      ADD_FAILURE() << path << " was read";
    }
    catch (const lumen::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos)
        << e.what();
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << path;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, VolumeDamaged,
  ::testing::Values(".nrrd", ".mha", ".nii", ".nii.gz"),
  [](const ::testing::TestParamInfo<const char*>& info)
  {
    std::string name = info.param + 1;
    std::replace(name.begin(), name.end(), '.', '_');
    return name;
  });

TEST(VolumeIO, MhdWithMissingRawIsAnError)
{
  ScratchFolder scratch;
  lumen::io::WriteVolume(MakeVolume(VTK_SHORT), scratch / "v.mhd");
  std::filesystem::remove(scratch / "v.raw");
  EXPECT_THROW(lumen::io::ReadVolume(scratch / "v.mhd"), lumen::Error);
}

namespace
{
/// Slice k of a stack: pixel (x, y) = 10 k + x + 3 y (grey) or (k, x, y) (colour). VTK writes
/// its row 0 as the bottom row of the file; ITK (and so Lumen's volume) reads the top row as
/// y = 0, so the value read at y is the one written at height - 1 - y.
vtkSmartPointer<vtkImageData> MakeSlice(int k, int components, int width = 5, int height = 4)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, components);
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, height - 1 - y, 0));
      if (components == 1)
      {
        p[0] = static_cast<unsigned char>(10 * k + x + 3 * y);
      }
      else
      {
        p[0] = static_cast<unsigned char>(k);
        p[1] = static_cast<unsigned char>(x);
        p[2] = static_cast<unsigned char>(y);
      }
    }
  }
  return image;
}

template <class TWriter>
void WriteSlice(vtkImageData* image, const std::filesystem::path& path)
{
  vtkNew<TWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.string().c_str());
  writer->Write();
}
} // namespace

TEST(VolumeIO, GreyStackInNaturalOrder)
{
  ScratchFolder scratch;
  for (int k = 0; k < 12; ++k)
  {
    WriteSlice<vtkPNGWriter>(MakeSlice(k, 1), scratch / ("slice" + std::to_string(k) + ".png"));
  }
  lumen::io::VolumeReadOptions options;
  options.StackSpacing = std::array<double, 3>{ 0.33, 0.33, 1.0 };
  options.StackOrigin = { 1.0, 2.0, 3.0 };
  auto volume = lumen::io::ReadVolume(scratch.path(), options);
  int dims[3];
  volume->GetDimensions(dims);
  ASSERT_EQ(dims[0], 5);
  ASSERT_EQ(dims[1], 4);
  ASSERT_EQ(dims[2], 12);
  EXPECT_EQ(volume->GetScalarType(), VTK_UNSIGNED_CHAR);
  EXPECT_EQ(volume->GetNumberOfScalarComponents(), 1);
  EXPECT_DOUBLE_EQ(volume->GetSpacing()[0], 0.33);
  EXPECT_DOUBLE_EQ(volume->GetSpacing()[2], 1.0);
  EXPECT_DOUBLE_EQ(volume->GetOrigin()[2], 3.0);
  for (int k : { 0, 1, 2, 9, 10, 11 })
  {
    EXPECT_EQ(volume->GetScalarComponentAsDouble(2, 3, k, 0), 10 * k + 2 + 9) << "slice " << k;
  }
}

TEST(VolumeIO, ColourStack)
{
  ScratchFolder scratch;
  for (int k = 0; k < 3; ++k)
  {
    WriteSlice<vtkBMPWriter>(MakeSlice(k, 3), scratch / ("c_" + std::to_string(k) + ".bmp"));
  }
  lumen::io::VolumeReadOptions options;
  options.StackSpacing = std::array<double, 3>{ 1.0, 1.0, 1.0 };
  auto volume = lumen::io::ReadVolume(scratch.path(), options);
  ASSERT_EQ(volume->GetNumberOfScalarComponents(), 3);
  EXPECT_EQ(volume->GetScalarType(), VTK_UNSIGNED_CHAR);
  EXPECT_EQ(volume->GetScalarComponentAsDouble(4, 1, 2, 0), 2);
  EXPECT_EQ(volume->GetScalarComponentAsDouble(4, 1, 2, 1), 4);
  EXPECT_EQ(volume->GetScalarComponentAsDouble(4, 1, 2, 2), 1);
}

TEST(VolumeIO, StackErrors)
{
  ScratchFolder scratch;
  lumen::io::VolumeReadOptions options;
  options.StackSpacing = std::array<double, 3>{ 1.0, 1.0, 1.0 };
  std::filesystem::create_directories(scratch / "empty");
  try
  {
    lumen::io::ReadVolume(scratch / "empty", options);
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }

  std::filesystem::create_directories(scratch / "mixed");
  WriteSlice<vtkPNGWriter>(MakeSlice(0, 1), scratch / "mixed" / "a1.png");
  WriteSlice<vtkPNGWriter>(MakeSlice(1, 1), scratch / "mixed" / "a2.png");
  WriteSlice<vtkPNGWriter>(MakeSlice(2, 1, 6, 4), scratch / "mixed" / "a3.png");
  try
  {
    lumen::io::ReadVolume(scratch / "mixed", options);
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("a3.png"), std::string::npos) << e.what();
  }

  try
  {
    lumen::io::ReadVolume(scratch / "mixed", {});
    ADD_FAILURE();
  }
  catch (const lumen::ParameterError& e)
  {
    EXPECT_NE(std::string(e.what()).find("--spacing"), std::string::npos) << e.what();
  }
}

namespace
{
/// Writes `count` one-slice DICOM files of series `uid` into `folder` (pixel value = 100 k + x).
void WriteDicomSeries(
  const std::filesystem::path& folder, const std::string& uid, int count, const std::string& prefix)
{
  using ImageType = itk::Image<short, 3>;
  for (int k = 0; k < count; ++k)
  {
    auto image = ImageType::New();
    ImageType::RegionType region;
    region.SetSize({ { 8, 6, 1 } });
    image->SetRegions(region);
    ImageType::SpacingType spacing;
    spacing[0] = 0.5;
    spacing[1] = 0.5;
    spacing[2] = 3.0;
    image->SetSpacing(spacing);
    ImageType::PointType origin;
    origin[0] = -2.0;
    origin[1] = -1.5;
    origin[2] = 10.0 + 3.0 * k;
    image->SetOrigin(origin);
    image->Allocate();
    for (int y = 0; y < 6; ++y)
    {
      for (int x = 0; x < 8; ++x)
      {
        image->SetPixel({ { x, y, 0 } }, static_cast<short>(100 * k + x - 50));
      }
    }
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    // The writer hands the image's dictionary to the ImageIO.
    itk::MetaDataDictionary& dictionary = image->GetMetaDataDictionary();
    itk::EncapsulateMetaData<std::string>(dictionary, "0008|0060", "CT");
    itk::EncapsulateMetaData<std::string>(dictionary, "0008|0016", "1.2.840.10008.5.1.4.1.1.2");
    itk::EncapsulateMetaData<std::string>(dictionary, "0020|000d", "1.2.826.0.1.3680043.2.1125.1");
    itk::EncapsulateMetaData<std::string>(dictionary, "0020|000e", uid);
    itk::EncapsulateMetaData<std::string>(
      dictionary, "0008|0018", uid + "." + std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(dictionary, "0020|0013", std::to_string(k + 1));
    auto writer = itk::ImageFileWriter<ImageType>::New();
    writer->SetImageIO(io);
    writer->SetInput(image);
    // Written in reverse name order, so reading must sort by position, not by name.
    writer->SetFileName((folder / (prefix + std::to_string(count - k) + ".dcm")).string());
    writer->Update();
  }
}
} // namespace

TEST(DicomIO, ReadsASeriesSortedByPosition)
{
  ScratchFolder scratch;
  WriteDicomSeries(scratch.path(), "1.2.826.0.1.3680043.2.1125.7", 4, "im");
  auto volume = lumen::io::ReadVolume(scratch.path());
  int dims[3];
  volume->GetDimensions(dims);
  ASSERT_EQ(dims[0], 8);
  ASSERT_EQ(dims[1], 6);
  ASSERT_EQ(dims[2], 4);
  EXPECT_EQ(volume->GetScalarType(), VTK_SHORT);
  EXPECT_NEAR(volume->GetSpacing()[0], 0.5, 1e-6);
  EXPECT_NEAR(volume->GetSpacing()[2], 3.0, 1e-6);
  EXPECT_NEAR(volume->GetOrigin()[2], 10.0, 1e-6);
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_EQ(volume->GetScalarComponentAsDouble(3, 2, k, 0), 100 * k + 3 - 50) << k;
  }
}

TEST(DicomIO, MixedSeriesNeedsASeriesUid)
{
  ScratchFolder scratch;
  const std::string first = "1.2.826.0.1.3680043.2.1125.11";
  const std::string second = "1.2.826.0.1.3680043.2.1125.12";
  WriteDicomSeries(scratch.path(), first, 2, "a");
  WriteDicomSeries(scratch.path(), second, 3, "b");
  try
  {
    lumen::io::ReadVolume(scratch.path());
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 DICOM series"), std::string::npos) << what;
    EXPECT_NE(what.find("--series"), std::string::npos) << what;
    EXPECT_NE(what.find(second), std::string::npos) << what;
  }
  lumen::io::VolumeReadOptions options;
  options.SeriesUid = second;
  auto volume = lumen::io::ReadVolume(scratch.path(), options);
  EXPECT_EQ(volume->GetDimensions()[2], 3);
  options.SeriesUid = "1.2.3.4.5";
  EXPECT_THROW(lumen::io::ReadVolume(scratch.path(), options), lumen::Error);
}

TEST(DicomIO, FolderWithoutDicomIsAnError)
{
  ScratchFolder scratch;
  std::ofstream(scratch / "notes.txt") << "no images here\n";
  std::ofstream(scratch / "fake.dcm") << "not DICOM either\n";
  ::testing::internal::CaptureStderr();
  try
  {
    lumen::io::ReadVolume(scratch.path());
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("no DICOM"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(scratch.path().string()), std::string::npos);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(DicomIO, ChestCTLoadsInHounsfieldUnits)
{
  LUMEN_REQUIRE_SHARED_DATA("chest-ct-dicom");
  const auto start = std::chrono::steady_clock::now();
  auto volume = lumen::io::ReadVolume(lumen::test::SharedDataDir() / "chest-ct-dicom");
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "chest CT DICOM read in " << seconds << " s" << std::endl;
  int dims[3];
  volume->GetDimensions(dims);
  EXPECT_EQ(dims[0], 512);
  EXPECT_EQ(dims[1], 512);
  EXPECT_EQ(dims[2], 141);
  EXPECT_NEAR(volume->GetSpacing()[0], 0.977, 0.001);
  EXPECT_NEAR(volume->GetSpacing()[1], 0.977, 0.001);
  EXPECT_NEAR(volume->GetSpacing()[2], 2.0, 1e-3);
  EXPECT_EQ(volume->GetScalarType(), VTK_SHORT);
  double range[2];
  volume->GetScalarRange(range);
  EXPECT_NEAR(range[0], -1024, 1.0);
  EXPECT_GT(range[1], 1500);
  EXPECT_LE(range[1], 3072);
  // Outside the body: air.
  EXPECT_LT(volume->GetScalarComponentAsDouble(2, 2, 70, 0), -900);
  // Slices sorted by position: the z of the first slice is the lowest (README: -164.5 .. 115.5).
  const lumen::ImageGeometry geometry = lumen::io::GetGeometry(volume);
  const double z0 = geometry.IndexToPhysical(Eigen::Vector3d(0, 0, 0))[2];
  const double z1 = geometry.IndexToPhysical(Eigen::Vector3d(0, 0, 140))[2];
  EXPECT_NEAR(std::min(z0, z1), -164.5, 0.01);
  EXPECT_NEAR(std::max(z0, z1), 115.5, 0.01);
}
