// Reading and writing texture images: PNG, JPEG, BMP -> a vtkImageData of unsigned char RGB or RGBA
// in VTK's image order (row 0 at the bottom, as vtkTexture expects). The 2013 report's `appendBMP`
// adds an alpha channel taken from a second, greyscale BMP of the same size: ReadTexture(path,
// alpha).
#ifndef lumenTextureIO_h
#define lumenTextureIO_h

#include <vtkSmartPointer.h>

#include <filesystem>

class vtkImageData;

namespace lumen
{
namespace io
{

/// Reads a PNG, JPEG or BMP texture as 3 (RGB) or 4 (RGBA) unsigned char components; a grey
/// image becomes RGB. Throws lumen::Error naming the file when it is missing, damaged, not 8-bit
/// or of an unknown extension.
vtkSmartPointer<vtkImageData> ReadTexture(const std::filesystem::path& path);

/// Reads `path` as RGB and takes the alpha channel from `alphaPath`, a greyscale image (BMP in
/// the report; PNG or JPEG work too) of the same width and height. Throws naming `alphaPath`
/// when its size differs or it is not grey (R = G = B for every pixel).
vtkSmartPointer<vtkImageData> ReadTexture(
  const std::filesystem::path& path, const std::filesystem::path& alphaPath);

/// Writes an unsigned char image (grey, RGB or RGBA) as PNG. Throws lumen::Error naming the file
/// when it cannot be written or the image is not 8-bit with 1 to 4 components.
void WriteTexture(vtkImageData* image, const std::filesystem::path& path);

/// True when the extension is one ReadTexture understands (.png, .jpg, .jpeg, .bmp).
bool IsTexturePath(const std::filesystem::path& path);

} // namespace io
} // namespace lumen

#endif
