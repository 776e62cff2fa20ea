#include "lumenBMPCheck.h"

#include "lumenError.h"

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

/// The fields of a BMP file's two headers that BMPImageIO reads.
struct BMPHeader
{
  std::uint64_t FileSize = 0;
  std::int64_t Offset = 0;
  std::uint32_t InfoSize = 0;
  std::int64_t Width = 0;
  std::int64_t Height = 0; // negative: rows top-down
  unsigned Depth = 0;
  std::uint32_t Compression = 0;
  std::uint32_t DataSize = 0;
};

std::uint32_t Little(const unsigned char* p, int bytes)
{
  std::uint32_t value = 0;
  for (int k = bytes - 1; k >= 0; --k)
  {
    value = (value << 8) | p[k];
  }
  return value;
}

/// Refuses `path` with `why` in the one-line form every reader uses.
[[noreturn]] void Refuse(const fs::path& path, const std::string& why)
{
  throw Error("cannot read " + Quoted(path) + ": not a valid BMP file (" + why + ")");
}

BMPHeader ReadHeader(std::ifstream& file, const fs::path& path)
{
  BMPHeader header;
  std::error_code error;
  header.FileSize = fs::file_size(path, error);
  unsigned char bytes[54] = {};
  file.read(reinterpret_cast<char*>(bytes), sizeof(bytes));
  const std::uint64_t got = static_cast<std::uint64_t>(file.gcount());
  if (error || got < 18 || bytes[0] != 'B' || bytes[1] != 'M')
  {
    Refuse(path, "no BMP header");
  }
  header.Offset = static_cast<std::int32_t>(Little(bytes + 10, 4));
  header.InfoSize = Little(bytes + 14, 4);
  if (header.InfoSize != 40 && header.InfoSize != 12)
  {
    Refuse(path,
      "an information header of " + std::to_string(header.InfoSize) +
        " bytes; only the 40-byte Windows and 12-byte OS/2 headers are read");
  }
  if (got < 14 + header.InfoSize)
  {
    Refuse(path, "the file ends inside its header");
  }
  if (header.InfoSize == 40)
  {
    header.Width = static_cast<std::int32_t>(Little(bytes + 18, 4));
    header.Height = static_cast<std::int32_t>(Little(bytes + 22, 4));
    header.Depth = Little(bytes + 28, 2);
    header.Compression = Little(bytes + 30, 4);
    header.DataSize = Little(bytes + 34, 4);
  }
  else
  {
    header.Width = static_cast<std::int16_t>(Little(bytes + 18, 2));
    header.Height = static_cast<std::int16_t>(Little(bytes + 20, 2));
    header.Depth = Little(bytes + 24, 2);
  }
  return header;
}

/// Follows the RLE8 codes as BMPImageIO decodes them and refuses any code that would read past
/// the data or write outside the image, and data that leaves pixels unset.
void CheckRLE8(
  const std::vector<unsigned char>& data, const BMPHeader& header, const fs::path& path)
{
  const std::size_t n = data.size();
  const std::int64_t width = header.Width;
  const std::int64_t height = header.Height;
  std::int64_t line = height - 1;
  std::int64_t column = 0;
  std::uint64_t set = 0;
  const auto run = [&](std::int64_t pixels, std::size_t at)
  {
    if (line < 0 || line >= height || column + pixels > width)
    {
      Refuse(path,
        "RLE8 code at byte " + std::to_string(at) + " writes outside the " + std::to_string(width) +
          " x " + std::to_string(height) + " image");
    }
    column += pixels;
    set += static_cast<std::uint64_t>(pixels);
  };
  std::size_t i = 0;
  while (i < n)
  {
    const std::size_t at = i;
    if (i + 1 >= n)
    {
      Refuse(path, "RLE8 data ends inside a code");
    }
    const unsigned first = data[i];
    const unsigned second = data[i + 1];
    i += 2;
    if (first != 0)
    {
      run(first, at);
    }
    else if (second == 0) // end of line
    {
      --line;
      column = 0;
    }
    else if (second == 1) // end of bitmap
    {
      break;
    }
    else if (second == 2) // delta
    {
      if (i + 1 >= n)
      {
        Refuse(path, "RLE8 data ends inside a code");
      }
      column += data[i];
      line -= data[i + 1];
      i += 2;
    }
    else // a run of `second` literal bytes, padded to an even count
    {
      if (i + second > n)
      {
        Refuse(path, "RLE8 data ends inside a code");
      }
      run(second, at);
      i += second + (second % 2);
    }
  }
  const std::uint64_t pixels =
    static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  if (set != pixels)
  {
    Refuse(path,
      "RLE8 data sets " + std::to_string(set) + " of the image's " + std::to_string(pixels) +
        " pixels");
  }
}

} // namespace

void CheckBMP(const fs::path& path)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
  {
    throw Error("cannot open " + Quoted(path));
  }
  const BMPHeader header = ReadHeader(file, path);
  if (header.Width <= 0 || header.Height == 0)
  {
    Refuse(path,
      "an image of " + std::to_string(header.Width) + " x " + std::to_string(header.Height) +
        " pixels");
  }
  if (header.Depth != 8 && header.Depth != 24 && header.Depth != 32)
  {
    Refuse(path, std::to_string(header.Depth) + " bits per pixel; only 8, 24 and 32 are read");
  }
  const bool rle8 = header.Compression == 1;
  if (header.Compression != 0 && !(rle8 && header.Depth == 8))
  {
    Refuse(path,
      "compression " + std::to_string(header.Compression) + " at " + std::to_string(header.Depth) +
        " bits per pixel; only uncompressed images and 8-bit RLE8 are read");
  }
  if (rle8 && header.Height < 0)
  {
    Refuse(path, "RLE8 rows stored top-down");
  }
  const std::int64_t headersEnd = 14 + static_cast<std::int64_t>(header.InfoSize);
  if (header.Offset < headersEnd || static_cast<std::uint64_t>(header.Offset) > header.FileSize)
  {
    Refuse(path,
      "pixel data offset " + std::to_string(header.Offset) + " outside the file's " +
        std::to_string(header.FileSize) + " bytes after its headers");
  }
  const std::uint64_t available = header.FileSize - static_cast<std::uint64_t>(header.Offset);
  if (!rle8)
  {
    const std::uint64_t rowBytes =
      (static_cast<std::uint64_t>(header.Width) * header.Depth / 8 + 3) / 4 * 4;
    const std::uint64_t needed = rowBytes * static_cast<std::uint64_t>(std::llabs(header.Height));
    if (needed > available)
    {
      Refuse(path,
        "truncated: its " + std::to_string(header.Width) + " x " +
          std::to_string(std::llabs(header.Height)) + " pixels need " + std::to_string(needed) +
          " bytes, the file holds " + std::to_string(available));
    }
    return;
  }
  if (header.DataSize == 0 || header.DataSize > available)
  {
    Refuse(path,
      "RLE8 data of " + std::to_string(header.DataSize) + " bytes where the file holds " +
        std::to_string(available));
  }
  std::vector<unsigned char> data(header.DataSize);
  file.seekg(header.Offset);
  file.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (static_cast<std::uint64_t>(file.gcount()) != data.size())
  {
    Refuse(path, "truncated RLE8 data");
  }
  CheckRLE8(data, header, path);
}

} // namespace detail
} // namespace io
} // namespace lumen
