// How large a volume a file announces, worked out in one place before anything is allocated:
// every reader of lumenVolumeIO.cxx sizes its buffer through CheckVolumeSize, in checked 64-bit
// arithmetic, so no count from a header is truncated on the way to an allocation or a read.
#ifndef lumenVolumeSize_h
#define lumenVolumeSize_h

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace lumen
{
namespace io
{

/// The number of values (voxels x components) of a volume of `size` voxels, each of
/// `components` values of `valueBytes` bytes. Each dimension must fit VTK's int extent, the
/// product must fit in 64 bits and the bytes must fit in `limit` (0: the memory available);
/// otherwise throws one lumen::Error naming `path`.
std::uint64_t CheckVolumeSize(const std::array<std::uint64_t, 3>& size, std::uint64_t components,
  std::uint64_t valueBytes, const std::filesystem::path& path, std::uint64_t limit);

/// The "sizes:" field of a NRRD header as it is written (UINT64_MAX for a number that is not
/// one or does not fit); empty when there is none.
std::vector<std::uint64_t> NrrdSizes(const std::filesystem::path& path);

/// The number of values a NRRD header's "sizes:" announces (0 when it has none), refused as
/// CheckVolumeSize refuses a size: ITK's NRRD reader keeps each size in 32 bits, so a size of
/// 2^32 + 2 would reach Lumen as 2 while the library reads 2^32 + 2 values.
std::uint64_t CheckNrrdSizes(const std::filesystem::path& path);

} // namespace io
} // namespace lumen

#endif
