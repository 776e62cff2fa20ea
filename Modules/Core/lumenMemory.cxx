#include "lumenMemory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

namespace lumen
{

bool RetainFreedMemory()
{
#if defined(__GLIBC__)
  constexpr int Threshold = 1 << 30;
  return mallopt(M_MMAP_THRESHOLD, Threshold) == 1 && mallopt(M_TRIM_THRESHOLD, Threshold) == 1;
#else
  return false;
#endif
}

long long MappedHeapBytes()
{
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  return static_cast<long long>(mallinfo2().hblkhd);
#else
  return -1;
#endif
}

std::optional<std::uint64_t> CheckedProduct(std::initializer_list<std::uint64_t> factors)
{
  std::uint64_t product = 1;
  for (const std::uint64_t factor : factors)
  {
    if (__builtin_mul_overflow(product, factor, &product))
    {
      return std::nullopt;
    }
  }
  return product;
}

std::uint64_t AvailableMemoryBytes()
{
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line))
  {
    std::istringstream fields(line);
    std::string key;
    std::uint64_t kib = 0;
    if (fields >> key >> kib && key == "MemAvailable:")
    {
      return CheckedProduct({ kib, 1024 }).value_or(UINT64_MAX);
    }
  }
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || pageSize <= 0)
  {
    return 0;
  }
  return CheckedProduct({ static_cast<std::uint64_t>(pages), static_cast<std::uint64_t>(pageSize) })
    .value_or(UINT64_MAX);
}

} // namespace lumen
