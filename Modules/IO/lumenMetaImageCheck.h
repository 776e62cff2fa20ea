// Internal: a look at a MetaImage header before ITK's MetaIO parses it. MetaIO reads each field
// that has one value per dimension (DimSize, ElementSpacing, Offset, TransformMatrix, ...) as
// many times as NDims says, without a bound: a header announcing NDims = 2999999999 kept it
// reading for minutes. It inflates compressed voxels until the stream ends or fails, and a zlib
// stream that asks for a preset dictionary does neither. This check refuses a count no image
// has, and such a stream, with one message naming the file.
#ifndef lumenMetaImageCheck_h
#define lumenMetaImageCheck_h

#include <filesystem>

namespace lumen
{
namespace io
{
namespace detail
{

/// Throws lumen::Error when the MetaImage header (.mha or .mhd) at `path` gives an NDims that
/// MetaIO reads (as a double, truncated) as less than 1 or more than MaxMetaImageDimensions, or
/// when its compressed voxels start a zlib stream with a preset dictionary.
void CheckMetaImageHeader(const std::filesystem::path& path);

/// The most dimensions a MetaImage may announce: MetaIO's own limit. Its object keeps 10
/// dimensions and 100 matrix entries; a header announcing more has its matrices (NDims²
/// numbers) written past those arrays.
constexpr int MaxMetaImageDimensions = 10;

} // namespace detail
} // namespace io
} // namespace lumen

#endif
