#include "lumenVolumeSize.h"

#include "lumenError.h"
#include "lumenMemory.h"

#include <vtkType.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{

std::vector<std::uint64_t> NrrdSizes(const fs::path& path)
{
  std::ifstream stream(path, std::ios::binary);
  std::vector<std::uint64_t> sizes;
  std::string line;
  // The header ends at the first empty line; a field is one line.
  for (int n = 0; n < 4096 && std::getline(stream, line) && !line.empty() && line != "\r"; ++n)
  {
    if (line.rfind("sizes:", 0) != 0)
    {
      continue;
    }
    std::istringstream fields(line.substr(6));
    for (std::string field; fields >> field;)
    {
      errno = 0;
      char* end = nullptr;
      const unsigned long long value = std::strtoull(field.c_str(), &end, 10);
      const bool whole = end && *end == '\0' && field[0] != '-';
      sizes.push_back(whole && errno != ERANGE ? value : UINT64_MAX);
    }
    break;
  }
  return sizes;
}

std::uint64_t CheckVolumeSize(const std::array<std::uint64_t, 3>& size, std::uint64_t components,
  std::uint64_t valueBytes, const fs::path& path, std::uint64_t limit)
{
  const std::string announced = std::to_string(size[0]) + "x" + std::to_string(size[1]) + "x" +
    std::to_string(size[2]) + " voxels of " + std::to_string(components) + " x " +
    std::to_string(valueBytes) + " bytes";
  if (size[0] < 1 || size[1] < 1 || size[2] < 1 || components < 1)
  {
    throw Error(
      "cannot read " + Quoted(path) + ": the header gives an empty image (" + announced + ")");
  }
  constexpr std::uint64_t MaxExtent = static_cast<std::uint64_t>(VTK_INT_MAX);
  const std::optional<std::uint64_t> values =
    CheckedProduct({ size[0], size[1], size[2], components });
  const std::optional<std::uint64_t> bytes =
    CheckedProduct({ values.value_or(UINT64_MAX), valueBytes });
  if (size[0] > MaxExtent || size[1] > MaxExtent || size[2] > MaxExtent || components > MaxExtent ||
    !values || !bytes)
  {
    throw Error("cannot read " + Quoted(path) + ": the header announces " + announced +
      ", more than any memory can hold (is the header's size right?)");
  }
  const std::uint64_t available = limit > 0 ? limit : AvailableMemoryBytes();
  if (available > 0 && *bytes > available)
  {
    std::ostringstream s;
    s << "cannot read " << Quoted(path) << ": the header announces " << announced << " ("
      << static_cast<double>(*bytes) / 1e9 << " GB), more than the "
      << static_cast<double>(available) / 1e9
      << " GB of memory available (is the header's size right?)";
    throw Error(s.str());
  }
  return *values;
}

std::uint64_t CheckNrrdSizes(const fs::path& path)
{
  const std::vector<std::uint64_t> sizes = NrrdSizes(path);
  std::string written;
  std::optional<std::uint64_t> values = 1;
  bool fits = true;
  for (const std::uint64_t size : sizes)
  {
    written += (written.empty() ? "" : " ") +
      (size == UINT64_MAX ? std::string("(too large)") : std::to_string(size));
    fits = fits && size <= static_cast<std::uint64_t>(VTK_INT_MAX);
    values = values ? CheckedProduct({ *values, size }) : std::nullopt;
  }
  if (!fits || !values)
  {
    throw Error("cannot read " + Quoted(path) + ": the header announces sizes " + written +
      ", more than any memory can hold (is the header's size right?)");
  }
  return sizes.empty() ? 0 : *values;
}

} // namespace io
} // namespace lumen
