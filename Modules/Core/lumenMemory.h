// Large buffers kept by the process once it has touched them. Lumen's stages allocate and free
// images and meshes of tens to hundreds of MB one after another (speed image, front, level set,
// mask; dual graph and texture buffers). By default glibc gives every block above its mmap
// threshold its own mapping and returns it to the system on free, so the next stage's buffer is
// faulted in page by page again: on a virtual machine that costs about 3 ms per MB, far more than
// the stages' own work on it. RetainFreedMemory() raises the thresholds so freed blocks stay in
// the heap and are reused; the resident size then stays at its high-water mark until exit.
#ifndef lumenMemory_h
#define lumenMemory_h

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>

namespace lumen
{

/// Keeps freed large blocks in the process for reuse (glibc: mmap and trim thresholds raised to
/// 1 GiB). Returns false where the C library offers no such setting. Call it once, early in main.
bool RetainFreedMemory();

/// Bytes the C library holds in separate mappings (blocks above the mmap threshold), or -1 where
/// it cannot tell: 0 after RetainFreedMemory() for any block below 1 GiB.
long long MappedHeapBytes();

/// The product of `factors`, or nothing when it does not fit in 64 bits. Every buffer sized from
/// counts a file announces (a volume's dimensions, components and bytes per value) is sized
/// through this, so no count is truncated to a narrower type on the way.
std::optional<std::uint64_t> CheckedProduct(std::initializer_list<std::uint64_t> factors);

/// Bytes of memory the system can still give this process without swapping (Linux: MemAvailable
/// of /proc/meminfo; elsewhere the physical memory), or 0 when it cannot tell.
std::uint64_t AvailableMemoryBytes();

} // namespace lumen

#endif
