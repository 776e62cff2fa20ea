// Internal: a dry run of libpng over a PNG's header before ITK's PNGImageIO reads it. ITK 5.2's
// PNGImageIO::ReadImageInformation calls png_read_info without setting an error jump, so any
// error libpng raises there (a bad chunk checksum, an IHDR with invalid values, a missing
// palette) makes libpng abort the process. This check makes the same libpng calls with an error
// handler that returns, and refuses such a file with one message naming it.
#ifndef lumenPNGCheck_h
#define lumenPNGCheck_h

#include <filesystem>

namespace lumen
{
namespace io
{
namespace detail
{

/// Throws lumen::Error when libpng cannot read the header chunks of the PNG file at `path` (the
/// chunks up to the first IDAT, read with the transformations PNGImageIO asks for).
void CheckPNG(const std::filesystem::path& path);

} // namespace detail
} // namespace io
} // namespace lumen

#endif
