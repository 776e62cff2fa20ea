// Internal: the data set of a DICOM file of the Deflated Explicit VR Little Endian transfer syntax
// (1.2.840.10008.1.2.1.99), inflated as GDCM's zip_istream inflates it, so that the walk over the
// element headers (lumenDicomCheck.h) can run over it before GDCM reads it. GDCM holds the whole
// inflated data set in memory, and reads it only when the deflate stream ends within the file.
#ifndef lumenDicomInflate_h
#define lumenDicomInflate_h

#include <cstdint>
#include <filesystem>
#include <string>

namespace lumen
{
namespace io
{
namespace detail
{

/// The bytes that the deflate stream starting at byte `at` of the file at `path` inflates to: raw
/// deflate (RFC 1951, no zlib header), after a gzip header (RFC 1952) when the stream starts with
/// one, which GDCM skips too. Bytes after the stream's end are ignored, as GDCM ignores them.
/// Throws one lumen::Error naming the file when the stream is corrupt, when the file ends before
/// the stream does, or when it inflates past `limit` bytes (0: the memory available).
std::string InflateDicomDataSet(
  const std::filesystem::path& path, std::uint64_t at, std::uint64_t limit);

} // namespace detail
} // namespace io
} // namespace lumen

#endif
