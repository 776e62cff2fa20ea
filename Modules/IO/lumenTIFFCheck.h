// Internal: a walk over a TIFF file's image directories before ITK's TIFFImageIO reads it. ITK
// 5.2's TIFFImageIO::ReadTIFFTags copies every tag libtiff does not know into the image's
// metadata; an ASCII value of one byte it copies with strlen, so a byte that is not the NUL the
// TIFF specification ends every ASCII value with makes it read past libtiff's one-byte buffer,
// it copies a DateTime's 20 bytes from a shorter value, and it asks libtiff for a DotRange's two
// values with one pointer. Its CanReadFile counts the directories with a libtiff that does not
// notice a chain of directories that loops, and so never returns. This check refuses such a
// file with one message naming it and the tag or the directory.
#ifndef lumenTIFFCheck_h
#define lumenTIFFCheck_h

#include <filesystem>

namespace lumen
{
namespace io
{
namespace detail
{

/// Throws lumen::Error when a directory of the TIFF (or BigTIFF) file at `path` holds an ASCII
/// entry of one byte that is not NUL, a DateTime of fewer than 20 bytes, or a DotRange, or when
/// its chain of directories loops. A file
/// whose header or directories libtiff cannot follow is left to libtiff, which refuses it.
void CheckTIFF(const std::filesystem::path& path);

} // namespace detail
} // namespace io
} // namespace lumen

#endif
