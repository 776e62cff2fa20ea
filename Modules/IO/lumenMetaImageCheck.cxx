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

} // namespace

void CheckMetaImageHeader(const fs::path& path)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
  {
    throw Error("cannot open " + Quoted(path));
  }
  std::string line;
  for (std::size_t n = 0; n < MaxHeaderLines && std::getline(file, line); ++n)
  {
    const auto equals = line.find('=');
    if (equals == std::string::npos)
    {
      continue;
    }
    const std::string key = Trim(line.substr(0, equals));
    if (key == "ElementDataFile")
    {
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
