#include "lumenMetaImageCheck.h"

#include "lumenError.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

/// The header's text ends at its ElementDataFile line (voxels follow in a .mha); a header is
/// never longer than this.
constexpr std::size_t MaxHeaderLines = 4096;

std::string Trim(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos)
  {
    return std::string();
  }
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

/// MetaIO inflates compressed voxels in a loop that ends on the stream's end or an error, and
/// so never ends on a zlib stream that asks for a preset dictionary (inflate returns
/// Z_NEED_DICT, which is neither). Looks at the first two bytes of the data: in this file after
/// its header (`name` LOCAL), else in the one data file the header names beside it.
void CheckCompressedData(const fs::path& path, std::ifstream& header, const std::string& name)
{
  unsigned char head[2] = {};
  std::ifstream other;
  std::istream* data = &header;
  if (name != "LOCAL")
  {
    if (name.find(' ') != std::string::npos || name.find('%') != std::string::npos)
    {
      return; // a list or pattern of files: left to MetaIO
    }
    other.open(path.parent_path() / name, std::ios::binary);
    data = &other;
  }
  if (!data->read(reinterpret_cast<char*>(head), 2))
  {
    return; // MetaIO refuses data that is not there
  }
  const bool zlib = (head[0] & 0x0F) == 8 && ((head[0] << 8) | head[1]) % 31 == 0;
  if (zlib && (head[1] & 0x20))
  {
    throw Error("cannot read " + Quoted(path) +
      ": not a valid MetaImage file (its compressed voxels are a zlib stream that needs a preset "
      "dictionary, which MetaImage never gives)");
  }
}

} // namespace

void CheckMetaImageHeader(const fs::path& path)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
  {
    throw Error("cannot open " + Quoted(path));
  }
  std::string line;
  bool compressed = false;
  for (std::size_t n = 0; n < MaxHeaderLines && std::getline(file, line); ++n)
  {
    const auto equals = line.find('=');
    if (equals == std::string::npos)
    {
      continue;
    }
    const std::string key = Trim(line.substr(0, equals));
    if (key == "CompressedData")
    {
      const std::string value = Trim(line.substr(equals + 1));
      compressed = value == "True" || value == "true" || value == "TRUE" || value == "1";
    }
    if (key == "ElementDataFile")
    {
      if (compressed)
      {
        CheckCompressedData(path, file, Trim(line.substr(equals + 1)));
      }
      return;
    }
    if (key != "NDims")
    {
      continue;
    }
    const std::string value = Trim(line.substr(equals + 1));
    errno = 0;
    char* end = nullptr;
    const long long dims = std::strtoll(value.c_str(), &end, 10);
    if (end == value.c_str() || errno == ERANGE || dims < 1 || dims > MaxMetaImageDimensions)
    {
      throw Error("cannot read " + Quoted(path) + ": not a valid MetaImage file (NDims = " +
        value.substr(0, 24) + (value.size() > 24 ? "…" : "") + "; an image has 1 to " +
        std::to_string(MaxMetaImageDimensions) + " dimensions)");
    }
  }
}

} // namespace detail
} // namespace io
} // namespace lumen
