#include "lumenPNGCheck.h"

#include "lumenError.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <memory>
#include <string>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

/// libpng's first error message, kept for the refusal.
struct PNGErrorState
{
  char Message[200] = "";
};

extern "C" void LumenPNGError(png_structp png, png_const_charp message)
{
  auto* state = static_cast<PNGErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->Message, sizeof(state->Message), "%s", message ? message : "");
  std::longjmp(png_jmpbuf(png), 1);
}

extern "C" void LumenPNGWarning(png_structp, png_const_charp) {}

/// Reads the header chunks of `file` as PNGImageIO::ReadImageInformation does; returns false
/// with libpng's message in `state` when libpng raised an error. Only plain C objects live in
/// this function, so the longjmp out of libpng skips no destructor.
bool ReadHeader(std::FILE* file, PNGErrorState* state)
{
  png_structp png =
    png_create_read_struct(PNG_LIBPNG_VER_STRING, state, LumenPNGError, LumenPNGWarning);
  if (!png)
  {
    std::snprintf(state->Message, sizeof(state->Message), "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png)))
  {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int bitDepth = 0;
  int colorType = 0;
  png_get_IHDR(png, info, &width, &height, &bitDepth, &colorType, nullptr, nullptr, nullptr);
  if (colorType == PNG_COLOR_TYPE_PALETTE)
  {
    png_set_packing(png);
  }
  if (colorType == PNG_COLOR_TYPE_GRAY && bitDepth < 8)
  {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  if (png_get_valid(png, info, PNG_INFO_tRNS))
  {
    png_set_tRNS_to_alpha(png);
  }
  png_read_update_info(png, info);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

} // namespace

void CheckPNG(const fs::path& path)
{
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(
    std::fopen(path.string().c_str(), "rb"), &std::fclose);
  if (!file)
  {
    throw Error("cannot open " + Quoted(path));
  }
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, sizeof(signature), file.get()) != sizeof(signature) ||
    png_sig_cmp(signature, 0, sizeof(signature)) != 0)
  {
    throw Error("cannot read " + Quoted(path) + ": not a PNG file (no PNG signature)");
  }
  std::rewind(file.get());
  PNGErrorState state;
  if (!ReadHeader(file.get(), &state))
  {
    throw Error("cannot read " + Quoted(path) + ": not a valid PNG file (" + state.Message + ")");
  }
}

} // namespace detail
} // namespace io
} // namespace lumen
