#include "lumenMetaImageCheck.h"

#include "lumenError.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <optional>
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
/// MetaIO's field records hold a name of this many characters (and its NUL).
constexpr std::size_t MaxNameLength = 254;

/// The whole number `text` starts with; none when it starts with none or passes long long.
std::optional<long long> ParseWhole(const std::string& text)
{
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || errno == ERANGE)
  {
    return std::nullopt;
  }
  return value;
}

/// The number `text` starts with, read as a double as MetaIO reads it; none when there is none.
std::optional<double> ParseNumber(const std::string& text)
{
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str())
  {
    return std::nullopt;
  }
  return value;
}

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
void CheckCompressedData(const fs::path& path, std::ifstream& header, const std::string& name,
  const std::optional<long long>& size)
{
  // MetaIO allocates the size the header gives before it reads.
  std::error_code error;
  const auto bytes = static_cast<long long>(fs::file_size(path, error));
  const long long left = error ? 0 : bytes - static_cast<long long>(header.tellg());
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
  const bool read = static_cast<bool>(data->read(reinterpret_cast<char*>(head), 2));
  const bool zlib = read && (head[0] & 0x0F) == 8 && ((head[0] << 8) | head[1]) % 31 == 0;
  if (zlib && (head[1] & 0x20))
  {
    throw Error("cannot read " + Quoted(path) +
      ": not a valid MetaImage file (its compressed voxels are a zlib stream that needs a preset "
      "dictionary, which MetaImage never gives)");
  }
  if (name == "LOCAL" && size && (*size <= 0 || *size > left))
  {
    throw Error("cannot read " + Quoted(path) +
      ": not a valid MetaImage file (CompressedDataSize = " + std::to_string(*size) + ", but " +
      std::to_string(left) + " bytes follow its header)");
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
  std::optional<long long> compressedSize;
  // After a field name on a line without '=' or ':', MetaIO takes the value after the next '='
  // or ':' in the lines that follow: the line holding it is that value, not a field of its own.
  bool valuePending = false;
  for (std::size_t n = 0; n < MaxHeaderLines && std::getline(file, line); ++n)
  {
    if (valuePending)
    {
      valuePending = line.find_first_of("=:") == std::string::npos;
      continue;
    }
    // MetaIO reads a field's name up to '=', ':' or the line's end, up to 499 characters, and
    // copies an unknown one into a record of MaxNameLength + 1.
    const std::string name = Trim(line.substr(0, line.find_first_of("=:\r")));
    if (name.size() > MaxNameLength)
    {
      throw Error("cannot read " + Quoted(path) + ": not a valid MetaImage file (line " +
        std::to_string(n + 1) + " has a field name of " + std::to_string(name.size()) +
        " characters; MetaImage's are at most " + std::to_string(MaxNameLength) + ")");
    }
    // MetaIO compares a field's name as a C string, so a NUL ends it ("ElementDataFile\0" is
    // ElementDataFile), takes '=' or ':' after it, and when the line has neither, reads the
    // value after the next one in the lines that follow.
    const auto equals = line.find_first_of("=:");
    std::string key = line.substr(0, equals);
    key = Trim(key.substr(0, key.find('\0')));
    if (equals == std::string::npos)
    {
      if (key == "ElementDataFile" || key == "CompressedData" || key == "CompressedDataSize" ||
        key == "NDims")
      {
        throw Error("cannot read " + Quoted(path) + ": not a valid MetaImage file (line " +
          std::to_string(n + 1) + " names the field " + key + " without '=' and a value)");
      }
      valuePending = !key.empty();
      continue;
    }
    // A flag is true when its value starts with T, t or 1.
    if (key == "CompressedData")
    {
      const std::string value = Trim(line.substr(equals + 1));
      compressed = !value.empty() && (value[0] == 'T' || value[0] == 't' || value[0] == '1');
    }
    if (key == "CompressedDataSize")
    {
      compressedSize = ParseWhole(Trim(line.substr(equals + 1)));
    }
    if (key == "ElementDataFile")
    {
      // MetaIO reads the value as a C string: up to its first NUL.
      std::string name = line.substr(equals + 1);
      name = Trim(name.substr(0, name.find('\0')));
      if (name.empty())
      {
        throw Error("cannot read " + Quoted(path) +
          ": not a valid MetaImage file (its ElementDataFile names no voxel data)");
      }
      const bool list = name.find(' ') != std::string::npos || name.find('%') != std::string::npos;
      std::error_code error;
      if (name != "LOCAL" && !list && !fs::is_regular_file(path.parent_path() / name, error))
      {
        // MetaIO reads on from a stream that failed to open (and asked for 2^63 bytes for
        // compressed voxels).
        throw Error("cannot read " + Quoted(path) + ": its voxel data file " +
          Quoted(path.parent_path() / name) + " does not exist");
      }
      if (compressed)
      {
        CheckCompressedData(path, file, name, compressedSize);
      }
      return;
    }
    if (key != "NDims")
    {
      continue;
    }
    // MetaIO reads the number as a double ("9e9" included) and truncates it.
    const std::string value = Trim(line.substr(equals + 1));
    const std::optional<double> dims = ParseNumber(value);
    if (!dims || !(*dims >= 1.0 && *dims < MaxMetaImageDimensions + 1.0))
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
