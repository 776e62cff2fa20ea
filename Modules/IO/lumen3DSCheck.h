// Internal: a walk over a 3DS file's chunk tree before vtk3DSImporter sees it. The importer
// trusts every chunk length, count and index it reads: a length past the end of the file makes
// it loop forever, a name without its terminating zero overflows a fixed buffer, a face that
// names a vertex the object does not have reads outside the vertex array (and vtkStripper's
// point-to-cell links are written outside theirs), and a list that ends in a few stray bytes is
// read as one more chunk whose header lies outside the list. This check refuses such a file
// with one message that names it and the chunk at fault.
#ifndef lumen3DSCheck_h
#define lumen3DSCheck_h

#include <filesystem>

namespace lumen
{
namespace io
{
namespace detail
{

/// Throws lumen::Error when the chunks, counts, names or face indices that vtk3DSImporter
/// reads do not fit the file.
void Check3DS(const std::filesystem::path& path);

} // namespace detail
} // namespace io
} // namespace lumen

#endif
