// The checks run before ITK's BMP and TIFF readers: well-formed uncompressed and RLE8 BMPs, and
// TIFFs, read with the right pixels; a header, RLE8 code or tag that would make ITK read or
// write out of bounds is refused on one line naming the file.
#include "lumenError.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace
{

using Bytes = std::vector<unsigned char>;

void Put(Bytes& out, std::uint32_t value, int bytes)
{
  for (int k = 0; k < bytes; ++k)
  {
    out.push_back(static_cast<unsigned char>(value >> (8 * k)));
  }
}

/// A BMP file with a 40-byte header, a greyscale palette when `depth` is 8, and `pixels`.
Bytes MakeBMP(int width, int height, int depth, int compression, const Bytes& pixels)
{
  const std::uint32_t palette = depth == 8 ? 1024 : 0;
  const std::uint32_t offset = 54 + palette;
  Bytes out = { 'B', 'M' };
  Put(out, offset + static_cast<std::uint32_t>(pixels.size()), 4);
  Put(out, 0, 4);
  Put(out, offset, 4);
  Put(out, 40, 4);
  Put(out, static_cast<std::uint32_t>(width), 4);
  Put(out, static_cast<std::uint32_t>(height), 4);
  Put(out, 1, 2);
  Put(out, static_cast<std::uint32_t>(depth), 2);
  Put(out, static_cast<std::uint32_t>(compression), 4);
  Put(out, static_cast<std::uint32_t>(pixels.size()), 4);
  Put(out, 2835, 4);
  Put(out, 2835, 4);
  Put(out, 0, 4);
  Put(out, 0, 4);
  for (std::uint32_t k = 0; k < palette / 4; ++k)
  {
    const auto grey = static_cast<unsigned char>(k);
    out.insert(out.end(), { grey, grey, grey, 0 });
  }
  out.insert(out.end(), pixels.begin(), pixels.end());
  return out;
}

fs::path Write(const fs::path& folder, const std::string& name, const Bytes& bytes)
{
  const fs::path path = folder / name;
  std::ofstream(path, std::ios::binary)
    .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

/// ReadVolume(path) refused on one line naming the file and saying `why`.
void ExpectRefused(const fs::path& path, const std::string& why)
{
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(path); }, path, why);
}

/// The first component of pixel (i, j) of a 2D volume.
double At(vtkImageData* image, int i, int j)
{
  return image->GetScalarComponentAsDouble(i, j, 0, 0);
}

} // namespace

TEST(BMPCheck, UncompressedAndRLE8FilesReadWithTheirPixels)
{
  lumen::test::ScratchFolder scratch;
  // 3 x 2, 24-bit, rows bottom-up and padded to 12 bytes; blue, green, red in each pixel.
  Bytes rows;
  for (int row = 0; row < 2; ++row)
  {
    for (int column = 0; column < 3; ++column)
    {
      rows.insert(rows.end(), { 0, 0, static_cast<unsigned char>(10 * (3 * row + column + 1)) });
    }
    rows.insert(rows.end(), 3, 0);
  }
  vtkSmartPointer<vtkImageData> rgb =
    lumen::io::ReadVolume(Write(scratch.path(), "rgb.bmp", MakeBMP(3, 2, 24, 0, rows)));
  ASSERT_EQ(rgb->GetDimensions()[0], 3);
  ASSERT_EQ(rgb->GetDimensions()[1], 2);
  double sum = 0;
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      sum += At(rgb, i, j);
    }
  }
  EXPECT_DOUBLE_EQ(sum, 210.0); // 10 + 20 + ... + 60, whatever the row order
  // 4 x 2, RLE8: a run of four 7s, end of line, three literal bytes 1, 2, 3 (padded to four)
  // and a run of one 9, end of bitmap.
  const Bytes codes = { 4, 7, 0, 0, 0, 3, 1, 2, 3, 0, 1, 9, 0, 1 };
  vtkSmartPointer<vtkImageData> rle =
    lumen::io::ReadVolume(Write(scratch.path(), "rle.bmp", MakeBMP(4, 2, 8, 1, codes)));
  ASSERT_EQ(rle->GetDimensions()[0], 4);
  std::vector<double> values;
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 4; ++i)
    {
      values.push_back(At(rle, i, j));
    }
  }
  std::sort(values.begin(), values.end());
  EXPECT_EQ(values, (std::vector<double>{ 1, 2, 3, 7, 7, 7, 7, 9 }));
}

TEST(BMPCheck, HeadersAndCodesThatReadOutOfBoundsAreRefused)
{
  lumen::test::ScratchFolder scratch;
  const fs::path folder = scratch.path();
  // RLE8 on a 24-bit image: BMPImageIO indexes an empty palette.
  ExpectRefused(Write(folder, "rle24.bmp", MakeBMP(3, 2, 24, 1, { 2, 0, 0, 1 })),
    "compression 1 at 24 bits per pixel");
  // A run longer than the row, an end of line past the last row, a delta off the image.
  ExpectRefused(Write(folder, "long-run.bmp", MakeBMP(4, 2, 8, 1, { 9, 7, 0, 1 })),
    "RLE8 code at byte 0 writes outside the 4 x 2 image");
  ExpectRefused(Write(folder, "past-last-row.bmp", MakeBMP(2, 1, 8, 1, { 2, 7, 0, 0, 2, 7, 0, 1 })),
    "RLE8 code at byte 4 writes outside");
  ExpectRefused(Write(folder, "delta-off.bmp", MakeBMP(2, 2, 8, 1, { 0, 2, 0, 5, 2, 7, 0, 1 })),
    "RLE8 code at byte 4 writes outside");
  // Codes that end inside a code, and codes that leave pixels unset.
  ExpectRefused(Write(folder, "cut-code.bmp", MakeBMP(4, 1, 8, 1, { 0, 4, 1, 2 })),
    "RLE8 data ends inside a code");
  ExpectRefused(Write(folder, "unset.bmp", MakeBMP(4, 2, 8, 1, { 4, 7, 0, 1 })),
    "RLE8 data sets 4 of the image's 8 pixels");
  // Uncompressed rows the file does not hold, and headers BMPImageIO does not read.
  ExpectRefused(Write(folder, "short.bmp", MakeBMP(3, 2, 24, 0, Bytes(12, 0))),
    "truncated: its 3 x 2 pixels need 24 bytes, the file holds 12");
  ExpectRefused(
    Write(folder, "depth16.bmp", MakeBMP(2, 2, 16, 0, Bytes(8, 0))), "16 bits per pixel");
  ExpectRefused(Write(folder, "empty.bmp", MakeBMP(0, 2, 24, 0, {})), "an image of 0 x 2 pixels");
  Bytes v5 = MakeBMP(2, 2, 24, 0, Bytes(16, 0));
  v5[14] = 124;
  ExpectRefused(Write(folder, "v5.bmp", v5), "an information header of 124 bytes");
}

namespace
{
/// A 4 x 3 8-bit greyscale TIFF (little endian, one strip) with one more tag, `tag`, of `type`
/// and `value`'s bytes (inline when they fit in 4, else after the pixels).
Bytes MakeTIFF(std::uint32_t tag, std::uint32_t type, const Bytes& value)
{
  struct Entry
  {
    std::uint32_t Tag, Type, Value;
  };
  const Entry entries[] = { { 256, 3, 4 }, { 257, 3, 3 }, { 258, 3, 8 }, { 259, 3, 1 },
    { 262, 3, 1 }, { 273, 4, 0 }, { 278, 3, 3 }, { 279, 4, 12 } };
  const std::uint32_t count = sizeof(entries) / sizeof(entries[0]) + 1;
  const std::uint32_t pixels = 8 + 2 + 12 * count + 4;
  Bytes out = { 'I', 'I', 42, 0 };
  Put(out, 8, 4);
  Put(out, count, 2);
  for (const Entry& entry : entries)
  {
    Put(out, entry.Tag, 2);
    Put(out, entry.Type, 2);
    Put(out, 1, 4);
    Put(out, entry.Tag == 273 ? pixels : entry.Value, entry.Type == 3 ? 2 : 4);
    if (entry.Type == 3)
    {
      Put(out, 0, 2);
    }
  }
  Put(out, tag, 2); // the last entry: every tag used here is above 279
  Put(out, type, 2);
  Put(out, static_cast<std::uint32_t>(value.size()), 4);
  Bytes inline4 = value.size() <= 4 ? value : Bytes();
  inline4.resize(4, 0);
  if (value.size() > 4)
  {
    Put(out, pixels + 12, 4);
  }
  else
  {
    out.insert(out.end(), inline4.begin(), inline4.end());
  }
  Put(out, 0, 4);
  for (int k = 0; k < 12; ++k)
  {
    out.push_back(static_cast<unsigned char>(10 * k));
  }
  if (value.size() > 4)
  {
    out.insert(out.end(), value.begin(), value.end());
  }
  return out;
}

Bytes Text(const std::string& text)
{
  return Bytes(text.begin(), text.end());
}
} // namespace

// ITK's TIFFImageIO copies a one-byte ASCII value of a tag libtiff does not know with strlen, and
// 20 bytes of a DateTime however short, and asks for a DotRange with one pointer where libtiff
// writes two: a NUL and a whole DateTime read, the others are refused before ITK goes astray.
TEST(TIFFCheck, ASCIIValuesITKWouldReadPastAreRefused)
{
  lumen::test::ScratchFolder scratch;
  const fs::path folder = scratch.path();
  for (const auto& [name, tiff] :
    { std::pair{ "nul.tif", MakeTIFF(65000, 2, { 0 }) },
      std::pair{ "date.tif", MakeTIFF(306, 2, Text(std::string("2026:12:17 20:00:00") + '\0')) } })
  {
    SCOPED_TRACE(name);
    vtkSmartPointer<vtkImageData> image = lumen::io::ReadVolume(Write(folder, name, tiff));
    ASSERT_EQ(image->GetDimensions()[0], 4);
    ASSERT_EQ(image->GetDimensions()[1], 3);
    EXPECT_DOUBLE_EQ(image->GetScalarRange()[1], 110.0);
  }
  ExpectRefused(Write(folder, "letter.tif", MakeTIFF(65000, 2, { 'A' })),
    "tag 65000 in image directory 0 holds a one-byte ASCII value that is not the NUL");
  ExpectRefused(
    Write(folder, "short-date.tif", MakeTIFF(306, 2, Text(std::string("2026:12:17") + '\0'))),
    "its DateTime (tag 306) in image directory 0 has a count of 11; TIFF gives it 20 bytes");
  // A directory whose next directory is itself: ITK's CanReadFile never returned.
  Bytes loop = MakeTIFF(65000, 2, { 0 });
  loop[8 + 2 + 12 * 9] = 8;
  ExpectRefused(Write(folder, "loop.tif", loop),
    "its image directories form a loop: directory 1 is the one at byte 8 again");
  // libtiff returns DotRange through two pointers; ITK passes one.
  ExpectRefused(Write(folder, "dot-range.tif", MakeTIFF(336, 3, { 0, 0, 255, 0 })),
    "it holds a DotRange (tag 336) in image directory 0");
  // Written with another type (here LONG): libtiff converts each value to one byte.
  ExpectRefused(Write(folder, "long-date.tif", MakeTIFF(306, 4, { 12, 0, 0, 0 })),
    "its DateTime (tag 306) in image directory 0 has a count of 4");
}
