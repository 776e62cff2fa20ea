// Internal: a check of a BMP file's header and pixel data before ITK's BMPImageIO reads it. ITK
// 5.2's BMPImageIO::Read trusts the header: it decodes RLE8 data with no bound on where a run
// writes (a run past a row's end, an end-of-line past the last row, a delta off the image), it
// takes any depth with compression 1 for RLE8 and then indexes an empty palette, and it reads
// the rows of a file shorter than its header says into memory it never fills. This check
// refuses such a file with one message naming it.
#ifndef lumenBMPCheck_h
#define lumenBMPCheck_h

#include <filesystem>

namespace lumen
{
namespace io
{
namespace detail
{

/// Throws lumen::Error unless the BMP file at `path` has a 40- or 12-byte information header, a
/// positive width, a non-zero height, 8, 24 or 32 bits per pixel, no compression (or RLE8 on an
/// 8-bit bottom-up image), and pixel data inside the file that fills every pixel of the image.
void CheckBMP(const std::filesystem::path& path);

} // namespace detail
} // namespace io
} // namespace lumen

#endif
