// Textures: PNG/JPEG/BMP read as uchar RGB(A), and the report's appendBMP alpha channel.
#include "lumenError.h"
#include "lumenTestSupport.h"
#include "lumenTextureIO.h"

#include <vtkBMPWriter.h>
#include <vtkImageData.h>
#include <vtkJPEGWriter.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>

#include <fstream>

using lumen::test::ScratchFolder;

namespace
{
/// A width x height image whose pixel (x, y) is (x * 10, y * 20, 200) or grey x * 10 + y.
vtkSmartPointer<vtkImageData> MakeImage(int width, int height, int components)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, components);
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      if (components == 1)
      {
        p[0] = static_cast<unsigned char>(x * 10 + y);
      }
      else
      {
        p[0] = static_cast<unsigned char>(x * 10);
        p[1] = static_cast<unsigned char>(y * 20);
        p[2] = 200;
      }
    }
  }
  return image;
}

template <class TWriter>
void Write(vtkImageData* image, const std::filesystem::path& path)
{
  vtkNew<TWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.string().c_str());
  writer->Write();
}
} // namespace

TEST(TextureIO, ReadsPngBmpAndJpegAsRGB)
{
  ScratchFolder scratch;
  Write<vtkPNGWriter>(MakeImage(7, 5, 3), scratch / "t.png");
  Write<vtkBMPWriter>(MakeImage(7, 5, 3), scratch / "t.bmp");
  Write<vtkJPEGWriter>(MakeImage(7, 5, 3), scratch / "t.jpg");
  Write<vtkPNGWriter>(MakeImage(7, 5, 1), scratch / "grey.png");
  for (const char* name : { "t.png", "t.bmp", "t.jpg" })
  {
    auto texture = lumen::io::ReadTexture(scratch / name);
    int dims[3];
    texture->GetDimensions(dims);
    EXPECT_EQ(dims[0], 7) << name;
    EXPECT_EQ(dims[1], 5) << name;
    EXPECT_EQ(texture->GetNumberOfScalarComponents(), 3) << name;
    EXPECT_EQ(texture->GetScalarType(), VTK_UNSIGNED_CHAR) << name;
    const auto* p = static_cast<unsigned char*>(texture->GetScalarPointer(4, 3, 0));
    const int tolerance = std::string(name) == "t.jpg" ? 12 : 0;
    EXPECT_NEAR(p[0], 40, tolerance) << name;
    EXPECT_NEAR(p[1], 60, tolerance) << name;
    EXPECT_NEAR(p[2], 200, tolerance) << name;
  }
  auto grey = lumen::io::ReadTexture(scratch / "grey.png");
  EXPECT_EQ(grey->GetNumberOfScalarComponents(), 3);
  const auto* g = static_cast<unsigned char*>(grey->GetScalarPointer(4, 3, 0));
  EXPECT_EQ(g[0], 43);
  EXPECT_EQ(g[1], 43);
  EXPECT_EQ(g[2], 43);
}

TEST(TextureIO, AlphaFromGreyBmp)
{
  ScratchFolder scratch;
  Write<vtkBMPWriter>(MakeImage(7, 5, 3), scratch / "colour.bmp");
  Write<vtkBMPWriter>(MakeImage(7, 5, 1), scratch / "alpha.bmp");
  auto texture = lumen::io::ReadTexture(scratch / "colour.bmp", scratch / "alpha.bmp");
  ASSERT_EQ(texture->GetNumberOfScalarComponents(), 4);
  for (int y = 0; y < 5; ++y)
  {
    for (int x = 0; x < 7; ++x)
    {
      const auto* p = static_cast<unsigned char*>(texture->GetScalarPointer(x, y, 0));
      EXPECT_EQ(p[0], x * 10);
      EXPECT_EQ(p[1], y * 20);
      EXPECT_EQ(p[2], 200);
      EXPECT_EQ(p[3], x * 10 + y) << x << "," << y;
    }
  }
}

TEST(TextureIO, AlphaOfAnotherSizeOrNotGreyIsRefused)
{
  ScratchFolder scratch;
  Write<vtkBMPWriter>(MakeImage(7, 5, 3), scratch / "colour.bmp");
  Write<vtkBMPWriter>(MakeImage(6, 5, 1), scratch / "small.bmp");
  try
  {
    lumen::io::ReadTexture(scratch / "colour.bmp", scratch / "small.bmp");
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("small.bmp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("same size"), std::string::npos) << e.what();
  }
  try
  {
    lumen::io::ReadTexture(scratch / "colour.bmp", scratch / "colour.bmp");
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("not greyscale"), std::string::npos) << e.what();
  }
}

TEST(TextureIO, DamagedAndUnknownFilesAreRefused)
{
  ScratchFolder scratch;
  {
    std::ofstream(scratch / "garbage.png") << "not a png";
    std::ofstream(scratch / "garbage.jpg") << "not a jpeg";
    std::ofstream(scratch / "garbage.bmp") << "not a bmp";
    std::ofstream(scratch / "texture.gif") << "GIF89a";
  }
  for (const char* name :
    { "garbage.png", "garbage.jpg", "garbage.bmp", "texture.gif", "missing.png" })
  {
    ::testing::internal::CaptureStderr();
    try
    {
      lumen::io::ReadTexture(scratch / name);
      ADD_FAILURE() << name << " was read";
    }
    catch (const lumen::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << name;
  }
}
