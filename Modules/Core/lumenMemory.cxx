#include "lumenMemory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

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

} // namespace lumen
