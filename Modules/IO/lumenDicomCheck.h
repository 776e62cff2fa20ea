// Internal: a walk over a DICOM file's data elements before GDCM reads it. GDCM sizes a value's
// buffer from the length the element announces and clears it before reading the value, so a
// small file announcing gigabytes takes seconds to minutes (or all memory) to refuse. This walk
// reads the element headers only (explicit and implicit VR little endian, explicit VR big endian,
// the file meta group, sequences and encapsulated pixel data of undefined length) and refuses a
// file whose element announces more bytes than the file has left, with one message naming the file
// and element. A VR that DICOM does not define is read as GDCM reads it, as UN (a 32-bit length).
// It also refuses what Debian's GDCM (built with assertions) aborts on: a tag followed by less
// than the rest of its header, a file that ends with its file meta group, a file meta element of
// undefined length, more than 4 samples per pixel, and an image geometry element (position,
// orientation, spacing, rescale) whose explicit VR is not DS. The data set of the deflated
// transfer syntax is inflated first (lumenDicomInflate.h) and walked as GDCM reads it: explicit
// VR only, up to an element without a VR, where GDCM stops.
#ifndef lumenDicomCheck_h
#define lumenDicomCheck_h

#include <cstdint>
#include <filesystem>

namespace lumen
{
namespace io
{
namespace detail
{

/// Throws lumen::Error when a data element of the DICOM file at `path` announces a value longer
/// than the rest of the file, when the file ends inside an element's header (4 bytes or more of
/// it present), when it ends with its file meta group, when a file meta element has an undefined
/// length, or when its Samples per Pixel passes 4. A deflated data set is walked once inflated,
/// and refused when its stream is corrupt or cut short, or inflates past `limit` bytes (0: the
/// memory available). A file that does not look like DICOM (no "DICM" marker and no group 0002 or
/// 0008 element first) is left to GDCM.
void CheckDicom(const std::filesystem::path& path, std::uint64_t limit = 0);

} // namespace detail
} // namespace io
} // namespace lumen

#endif
