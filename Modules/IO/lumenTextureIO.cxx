#include "lumenTextureIO.h"

#include "lumenError.h"
#include "lumenOutput.h"
#include "lumenVTKErrorCapture.h"

#include <vtkBMPReader.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageReader2.h>
#include <vtkJPEGReader.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cctype>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace
{

std::string Extension(const fs::path& path)
{
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// The image as the reader gives it (1-4 unsigned char components), checked.
vtkSmartPointer<vtkImageData> ReadRaw(const fs::path& path)
{
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
  {
    throw Error("cannot read " + Quoted(path) + ": no such file");
  }
  const std::string ext = Extension(path);
  vtkSmartPointer<vtkImageReader2> reader;
  if (ext == ".png")
  {
    reader = vtkSmartPointer<vtkPNGReader>::New();
  }
  else if (ext == ".jpg" || ext == ".jpeg")
  {
    reader = vtkSmartPointer<vtkJPEGReader>::New();
  }
  else if (ext == ".bmp")
  {
    reader = vtkSmartPointer<vtkBMPReader>::New();
  }
  else
  {
    throw Error("cannot read " + Quoted(path) + ": unknown texture extension '" + ext +
      "' (textures: .png, .jpg, .jpeg, .bmp)");
  }
  const std::string name = path.string();
  detail::VTKErrorCapture capture;
  capture.Watch(reader);
  if (!reader->CanReadFile(name.c_str()))
  {
    throw Error("cannot read " + Quoted(path) + ": not a valid " + reader->GetDescriptiveName() +
      " file (damaged, truncated or another format)");
  }
  reader->SetFileName(name.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (capture.HasError() || !scalars || image->GetNumberOfPoints() == 0)
  {
    throw Error("cannot read " + Quoted(path) + ": not a valid " + reader->GetDescriptiveName() +
      " file (damaged, truncated or another format)");
  }
  if (scalars->GetDataType() != VTK_UNSIGNED_CHAR || scalars->GetNumberOfComponents() > 4)
  {
    throw Error("cannot read " + Quoted(path) +
      ": a texture must have 8-bit grey, RGB or RGBA "
      "pixels (it has " +
      std::to_string(scalars->GetNumberOfComponents()) + " x " + scalars->GetDataTypeAsString() +
      ")");
  }
  int dims[3];
  image->GetDimensions(dims);
  if (dims[2] != 1)
  {
    throw Error("cannot read " + Quoted(path) + ": a texture must be a 2D image");
  }
  vtkSmartPointer<vtkImageData> result = image;
  return result;
}

/// Copies `input` into a new image with `components` channels: grey is repeated into R, G, B;
/// alpha (when present and wanted) is kept, else dropped.
vtkSmartPointer<vtkImageData> Expand(vtkImageData* input, int components)
{
  auto output = vtkSmartPointer<vtkImageData>::New();
  output->SetExtent(input->GetExtent());
  output->SetSpacing(input->GetSpacing());
  output->SetOrigin(input->GetOrigin());
  output->AllocateScalars(VTK_UNSIGNED_CHAR, components);
  const int in = input->GetNumberOfScalarComponents();
  const auto* source = static_cast<const unsigned char*>(input->GetScalarPointer());
  auto* target = static_cast<unsigned char*>(output->GetScalarPointer());
  const vtkIdType pixels = input->GetNumberOfPoints();
  for (vtkIdType p = 0; p < pixels; ++p)
  {
    const unsigned char* s = source + p * in;
    unsigned char* t = target + p * components;
    const bool grey = in < 3;
    t[0] = s[0];
    t[1] = grey ? s[0] : s[1];
    t[2] = grey ? s[0] : s[2];
    if (components == 4)
    {
      t[3] = (in == 2 || in == 4) ? s[in - 1] : 255;
    }
  }
  return output;
}

} // namespace

void WriteTexture(vtkImageData* image, const fs::path& path)
{
  if (!image || image->GetScalarType() != VTK_UNSIGNED_CHAR ||
    image->GetNumberOfScalarComponents() < 1 || image->GetNumberOfScalarComponents() > 4)
  {
    throw Error("cannot write '" + path.string() + "': a texture is 8-bit with 1 to 4 components");
  }
  detail::VTKErrorCapture errors;
  vtkNew<vtkPNGWriter> writer;
  errors.Watch(writer);
  writer->SetInputData(image);
  writer->SetFileName(path.string().c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0 || errors.HasError() || !fs::exists(path))
  {
    throw Error("cannot write '" + DisplayPath(path).string() +
      "' (is the folder writable and the disk not full?)");
  }
}

bool IsTexturePath(const fs::path& path)
{
  const std::string ext = Extension(path);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

vtkSmartPointer<vtkImageData> ReadTexture(const fs::path& path)
{
  vtkSmartPointer<vtkImageData> raw = ReadRaw(path);
  const int in = raw->GetNumberOfScalarComponents();
  if (in == 3 || in == 4)
  {
    return raw;
  }
  return Expand(raw, in == 2 ? 4 : 3);
}

vtkSmartPointer<vtkImageData> ReadTexture(const fs::path& path, const fs::path& alphaPath)
{
  vtkSmartPointer<vtkImageData> colour = ReadRaw(path);
  vtkSmartPointer<vtkImageData> alpha = ReadRaw(alphaPath);
  int dims[3];
  int alphaDims[3];
  colour->GetDimensions(dims);
  alpha->GetDimensions(alphaDims);
  if (dims[0] != alphaDims[0] || dims[1] != alphaDims[1])
  {
    throw Error("alpha image " + Quoted(alphaPath) + " is " + std::to_string(alphaDims[0]) + "x" +
      std::to_string(alphaDims[1]) + " but the texture " + Quoted(path) + " is " +
      std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "; they must be the same size");
  }
  const int ac = alpha->GetNumberOfScalarComponents();
  const auto* a = static_cast<const unsigned char*>(alpha->GetScalarPointer());
  const vtkIdType pixels = alpha->GetNumberOfPoints();
  if (ac >= 3)
  {
    for (vtkIdType p = 0; p < pixels; ++p)
    {
      const unsigned char* s = a + p * ac;
      if (s[0] != s[1] || s[0] != s[2])
      {
        throw Error("alpha image " + Quoted(alphaPath) + " is not greyscale (pixel " +
          std::to_string(p % alphaDims[0]) + "," + std::to_string(p / alphaDims[0]) +
          " has different red, green and blue)");
      }
    }
  }
  vtkSmartPointer<vtkImageData> result = Expand(colour, 4);
  auto* t = static_cast<unsigned char*>(result->GetScalarPointer());
  for (vtkIdType p = 0; p < pixels; ++p)
  {
    t[4 * p + 3] = a[p * ac];
  }
  return result;
}

} // namespace io
} // namespace lumen
