// Volume reading and writing through ITK. Single files (NRRD, MetaImage, NIfTI, 2D images) go
// through their itk::ImageIOBase directly, straight into the vtkImageData buffer, so every pixel
// type the file holds is kept without one template instantiation per type. A DICOM series goes
// through itk::ImageSeriesReader (it orders slices by position and derives the slice spacing),
// then through the ITK->VTK hand-over of lumenITKVTKBridge.h.
#include "lumenVolumeIO.h"

#include "lumenBMPCheck.h"
#include "lumenChildProcessRead.h"
#include "lumenDicomCheck.h"
#include "lumenError.h"
#include "lumenITKVTKBridge.h"
#include "lumenLog.h"
#include "lumenMetaImageCheck.h"
#include "lumenOutput.h"
#include "lumenPNGCheck.h"
#include "lumenTIFFCheck.h"
#include "lumenVolumeSize.h"

#include <itkBMPImageIO.h>
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImageSeriesReader.h>
#include <itkJPEGImageIO.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <itkPNGImageIO.h>
#include <itkTIFFImageIO.h>

#include <gdcmTrace.h>
#include <nifti1_io.h>

#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace
{

/// An ITK exception's description without its "ITK ERROR: Class(0x...): " prefix, on one line:
/// teem's chain of NRRD messages keeps only its last, and a trail of messages one per line keeps
/// its first and last (they say what went wrong).
std::string Reason(const itk::ExceptionObject& e)
{
  std::string text = e.GetDescription();
  // teem (NRRD) chains one "[nrrd] function: ..." message per call level; the last says why.
  const size_t teem = text.rfind("[nrrd] ");
  if (teem != std::string::npos)
  {
    text = text.substr(teem + 7);
    const size_t colon = text.find(": ");
    if (colon != std::string::npos && text[0] == '_')
    {
      text = text.substr(colon + 2);
    }
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    {
      text.pop_back();
    }
    return text;
  }
  for (const char* prefix : { "ITK ERROR: ", "itk::ERROR: " })
  {
    if (text.rfind(prefix, 0) == 0)
    {
      const size_t end = text.find("): ");
      if (end != std::string::npos)
      {
        text = text.substr(end + 3);
      }
    }
  }
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);)
  {
    if (line.find_first_not_of(" \t\r") != std::string::npos)
    {
      lines.push_back(line.substr(0, line.find_last_not_of(" \t\r") + 1));
    }
  }
  if (lines.size() < 2)
  {
    return lines.empty() ? text : lines.front();
  }
  return lines.front() + " " + lines.back();
}

/// Lower-case extension, with ".nii.gz" kept whole.
std::string Extension(const fs::path& path)
{
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name.size() > 7 && name.compare(name.size() - 7, 7, ".nii.gz") == 0)
  {
    return ".nii.gz";
  }
  const size_t dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot);
}

bool IsSliceExtension(const std::string& ext)
{
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
    ext == ".tiff";
}

bool IsVolumeFileExtension(const std::string& ext)
{
  return ext == ".nrrd" || ext == ".nhdr" || ext == ".mha" || ext == ".mhd" || ext == ".nii" ||
    ext == ".nii.gz";
}

/// The ImageIO for a file extension (no factory: the set of formats is explicit).
itk::ImageIOBase::Pointer CreateImageIO(const std::string& ext)
{
  if (ext == ".nrrd" || ext == ".nhdr")
  {
    return itk::NrrdImageIO::New().GetPointer();
  }
  if (ext == ".mha" || ext == ".mhd")
  {
    return itk::MetaImageIO::New().GetPointer();
  }
  if (ext == ".nii" || ext == ".nii.gz")
  {
    return itk::NiftiImageIO::New().GetPointer();
  }
  if (ext == ".png")
  {
    return itk::PNGImageIO::New().GetPointer();
  }
  if (ext == ".jpg" || ext == ".jpeg")
  {
    return itk::JPEGImageIO::New().GetPointer();
  }
  if (ext == ".bmp")
  {
    return itk::BMPImageIO::New().GetPointer();
  }
  if (ext == ".tif" || ext == ".tiff")
  {
    return itk::TIFFImageIO::New().GetPointer();
  }
  return nullptr;
}

const char* FormatName(const std::string& ext)
{
  if (ext == ".nrrd" || ext == ".nhdr")
  {
    return "NRRD";
  }
  if (ext == ".mha" || ext == ".mhd")
  {
    return "MetaImage";
  }
  if (ext == ".nii" || ext == ".nii.gz")
  {
    return "NIfTI";
  }
  if (ext == ".png")
  {
    return "PNG";
  }
  if (ext == ".jpg" || ext == ".jpeg")
  {
    return "JPEG";
  }
  if (ext == ".bmp")
  {
    return "BMP";
  }
  return "TIFF";
}

/// Keeps ITK's warnings (printed straight to stderr by its output window) off the console while
/// a file is read; failures are exceptions, turned into one lumen::Error.
class QuietITK
{
public:
  QuietITK()
    : Previous(itk::Object::GetGlobalWarningDisplay())
  {
    itk::Object::GlobalWarningDisplayOff();
    // GDCM prints its own warnings ("Unknown/Unhandle MediaStorage") straight to stderr.
    gdcm::Trace::WarningOff();
    gdcm::Trace::DebugOff();
    gdcm::Trace::ErrorOff();
  }
  ~QuietITK() { itk::Object::SetGlobalWarningDisplay(this->Previous); }
  QuietITK(const QuietITK&) = delete;
  QuietITK& operator=(const QuietITK&) = delete;

private:
  bool Previous;
};

int ToVTKType(itk::IOComponentEnum type)
{
  switch (type)
  {
    case itk::IOComponentEnum::UCHAR:
      return VTK_UNSIGNED_CHAR;
    case itk::IOComponentEnum::CHAR:
      return VTK_SIGNED_CHAR;
    case itk::IOComponentEnum::USHORT:
      return VTK_UNSIGNED_SHORT;
    case itk::IOComponentEnum::SHORT:
      return VTK_SHORT;
    case itk::IOComponentEnum::UINT:
      return VTK_UNSIGNED_INT;
    case itk::IOComponentEnum::INT:
      return VTK_INT;
    case itk::IOComponentEnum::ULONG:
      return VTK_UNSIGNED_LONG;
    case itk::IOComponentEnum::LONG:
      return VTK_LONG;
    case itk::IOComponentEnum::ULONGLONG:
      return VTK_UNSIGNED_LONG_LONG;
    case itk::IOComponentEnum::LONGLONG:
      return VTK_LONG_LONG;
    case itk::IOComponentEnum::FLOAT:
      return VTK_FLOAT;
    case itk::IOComponentEnum::DOUBLE:
      return VTK_DOUBLE;
    default:
      return -1;
  }
}

itk::IOComponentEnum ToITKType(int vtkType)
{
  switch (vtkType)
  {
    case VTK_UNSIGNED_CHAR:
      return itk::IOComponentEnum::UCHAR;
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return itk::IOComponentEnum::CHAR;
    case VTK_UNSIGNED_SHORT:
      return itk::IOComponentEnum::USHORT;
    case VTK_SHORT:
      return itk::IOComponentEnum::SHORT;
    case VTK_UNSIGNED_INT:
      return itk::IOComponentEnum::UINT;
    case VTK_INT:
      return itk::IOComponentEnum::INT;
    case VTK_UNSIGNED_LONG:
      return itk::IOComponentEnum::ULONG;
    case VTK_LONG:
      return itk::IOComponentEnum::LONG;
    case VTK_UNSIGNED_LONG_LONG:
      return itk::IOComponentEnum::ULONGLONG;
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      return itk::IOComponentEnum::LONGLONG;
    case VTK_FLOAT:
      return itk::IOComponentEnum::FLOAT;
    case VTK_DOUBLE:
      return itk::IOComponentEnum::DOUBLE;
    default:
      return itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  }
}

/// Sets the image's dimensions to `size` and allocates its scalars, sized by CheckVolumeSize,
/// with malloc, so a failure is one lumen::Error naming `path`, not an exception from deep
/// inside VTK.
void* AllocateVolume(vtkImageData* image, const std::array<std::uint64_t, 3>& size, int vtkType,
  std::uint64_t components, const fs::path& path, std::uint64_t limit)
{
  const auto valueBytes = static_cast<std::uint64_t>(vtkDataArray::GetDataTypeSize(vtkType));
  const std::uint64_t values = CheckVolumeSize(size, components, valueBytes, path, limit);
  void* pointer = std::malloc(static_cast<size_t>(values * valueBytes));
  if (!pointer)
  {
    throw Error("cannot read " + Quoted(path) + ": not enough memory for its " +
      std::to_string(values * valueBytes) + " bytes of voxels");
  }
  image->SetDimensions(
    static_cast<int>(size[0]), static_cast<int>(size[1]), static_cast<int>(size[2]));
  auto array = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(vtkType));
  array->SetNumberOfComponents(static_cast<int>(components));
  array->SetVoidArray(
    pointer, static_cast<vtkIdType>(values), 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  array->SetName("ImageScalars");
  image->GetPointData()->SetScalars(array);
  return pointer;
}

/// ITK's NIfTI reader accepts a file whose voxel data is cut short. The header gives where the
/// data starts; a .nii must be long enough, and a .nii.gz's gzip trailer (the uncompressed
/// length, modulo 2^32) must match.
void CheckNiftiLength(const fs::path& path, const std::string& ext, std::uint64_t dataBytes)
{
  nifti_set_debug_level(0);
  nifti_image* header = nifti_image_read(path.string().c_str(), 0);
  if (!header)
  {
    throw Error("cannot read " + Quoted(path) + ": not a readable NIfTI file");
  }
  const std::uint64_t offset =
    header->iname_offset > 0 ? static_cast<std::uint64_t>(header->iname_offset) : 352u;
  nifti_image_free(header);
  const std::uint64_t expected = offset + dataBytes;
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  if (ext == ".nii")
  {
    if (size < expected)
    {
      throw Error("cannot read " + Quoted(path) + ": truncated NIfTI file (" +
        std::to_string(expected) + " bytes expected, it has " + std::to_string(size) + ")");
    }
    return;
  }
  std::ifstream stream(path, std::ios::binary);
  unsigned char trailer[4] = {};
  stream.seekg(-4, std::ios::end);
  if (size < 18 || !stream.read(reinterpret_cast<char*>(trailer), 4))
  {
    throw Error("cannot read " + Quoted(path) + ": truncated NIfTI file");
  }
  const std::uint32_t isize = static_cast<std::uint32_t>(trailer[0]) |
    (static_cast<std::uint32_t>(trailer[1]) << 8) | (static_cast<std::uint32_t>(trailer[2]) << 16) |
    (static_cast<std::uint32_t>(trailer[3]) << 24);
  // A little padding after the voxels is allowed; a cut-off stream ends in random bytes.
  if (static_cast<std::uint32_t>(isize - static_cast<std::uint32_t>(expected)) > (1u << 20))
  {
    throw Error("cannot read " + Quoted(path) +
      ": truncated or damaged NIfTI file (its gzip "
      "stream does not hold the " +
      std::to_string(expected) + " bytes the header describes)");
  }
}

/// A voxel step larger than a kilometre is a damaged header, not an image.
constexpr double MaxNiftiAxisMm = 1e6;

/// ITK's NIfTI reader takes the direction from the header's qform or sform through a
/// single-precision SVD, which aborts the process (vnl's assert_finite) on a NaN or infinite
/// entry and never ends on entries whose squares overflow a float (1e37 mm, found by fuzzing).
/// So a header is refused before ITK reads it when its voxel size or the axes of its qform or
/// sform hold such a value, or one larger than MaxNiftiAxisMm.
void CheckNiftiFinite(const fs::path& path)
{
  nifti_set_debug_level(0);
  nifti_image* header = nifti_image_read(path.string().c_str(), 0);
  if (!header)
  {
    throw Error("cannot read " + Quoted(path) + ": not a readable NIfTI file");
  }
  const auto sane = [](double value) { return std::abs(value) <= MaxNiftiAxisMm; };
  bool finite = std::isfinite(header->dx) && std::isfinite(header->dy) && std::isfinite(header->dz);
  bool bounded = sane(header->dx) && sane(header->dy) && sane(header->dz);
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      const double q = header->qto_xyz.m[r][c];
      const double s = header->sto_xyz.m[r][c];
      finite = finite && std::isfinite(q) && std::isfinite(s);
      bounded = bounded && (c == 3 || (sane(q) && sane(s))); // the SVD sees the 3 x 3 axes
    }
  }
  nifti_image_free(header);
  if (!finite)
  {
    throw Error("cannot read " + Quoted(path) +
      ": its voxel size or orientation (qform, sform) holds a NaN or infinite value");
  }
  if (!bounded)
  {
    throw Error("cannot read " + Quoted(path) +
      ": its voxel size or orientation (qform, sform) holds a value past 1e6 mm (is the header "
      "damaged?)");
  }
}

/// MetaImage reports data it could not read on std::cerr and carries on; this keeps that text
/// off the console and lets the caller ask whether it happened.
class CerrCapture
{
public:
  CerrCapture()
    : Previous(std::cerr.rdbuf(this->Text.rdbuf()))
  {
  }
  ~CerrCapture() { std::cerr.rdbuf(this->Previous); }
  CerrCapture(const CerrCapture&) = delete;
  CerrCapture& operator=(const CerrCapture&) = delete;
  std::string Get() const { return this->Text.str(); }

private:
  std::ostringstream Text;
  std::streambuf* Previous;
};

/// Refuses a spacing or direction no image can have (zero, negative, NaN, a singular
/// direction): every later stage divides by the spacing or inverts the direction.
void CheckGeometry(
  const fs::path& path, const double spacing[3], const double origin[3], const double direction[9])
{
  std::ostringstream s;
  s << spacing[0] << " x " << spacing[1] << " x " << spacing[2];
  for (int i = 0; i < 3; ++i)
  {
    if (!std::isfinite(spacing[i]) || !(spacing[i] > 0.0))
    {
      throw Error("cannot read " + Quoted(path) + ": its voxel spacing is " + s.str() +
        " mm; every spacing must be a positive number (is the header damaged?)");
    }
    if (!std::isfinite(origin[i]))
    {
      throw Error("cannot read " + Quoted(path) + ": its origin is not a finite point");
    }
  }
  const double* d = direction;
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
    d[2] * (d[3] * d[7] - d[4] * d[6]);
  if (!std::isfinite(det) || std::abs(det) < 1e-6)
  {
    throw Error("cannot read " + Quoted(path) +
      ": its axis directions are not finite or not independent (is the header damaged?)");
  }
}

/// Reads one image file (2D or 3D) through its ImageIO into a vtkImageData.
vtkSmartPointer<vtkImageData> ReadImageFile(
  const fs::path& path, const std::string& ext, std::uint64_t memoryLimit)
{
  itk::ImageIOBase::Pointer io = CreateImageIO(ext);
  const std::string name = path.string();
  QuietITK quiet;
  CerrCapture cerr;
  try
  {
    // Before CanReadFile: BMPImageIO's refuses a newer header without saying so, TIFFImageIO's
    // loops forever on a chain of directories that loops, and MetaIO reads an NDims of
    // billions.
    if (ext == ".bmp")
    {
      detail::CheckBMP(path);
    }
    if (ext == ".tif" || ext == ".tiff")
    {
      detail::CheckTIFF(path);
    }
    if (ext == ".mha" || ext == ".mhd")
    {
      detail::CheckMetaImageHeader(path);
    }
    if (!io->CanReadFile(name.c_str()))
    {
      throw Error("cannot read " + Quoted(path) + ": not a readable " + FormatName(ext) +
        " file (damaged, truncated or another format)");
    }
    if (ext == ".png")
    {
      detail::CheckPNG(path);
    }
    std::uint64_t announced = 0;
    if (ext == ".nrrd" || ext == ".nhdr")
    {
      announced = CheckNrrdSizes(path);
    }
    if (ext == ".nii" || ext == ".nii.gz")
    {
      CheckNiftiFinite(path);
    }
    io->SetFileName(name);
    io->ReadImageInformation();
    const unsigned int dimensions = io->GetNumberOfDimensions();
    for (unsigned int i = 3; i < dimensions; ++i)
    {
      if (io->GetDimensions(i) > 1)
      {
        throw Error("cannot read " + Quoted(path) + ": it has " + std::to_string(dimensions) +
          " dimensions; Lumen reads 2D and 3D images");
      }
    }
    const int vtkType = ToVTKType(io->GetComponentType());
    if (vtkType < 0)
    {
      throw Error("cannot read " + Quoted(path) + ": unsupported pixel component type " +
        itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType()));
    }
    std::array<std::uint64_t, 3> size{ 1, 1, 1 };
    double spacing[3] = { 1, 1, 1 };
    double origin[3] = { 0, 0, 0 };
    double direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    const unsigned int used = std::min(dimensions, 3u);
    for (unsigned int i = 0; i < used; ++i)
    {
      size[i] = io->GetDimensions(i);
      spacing[i] = io->GetSpacing(i);
      origin[i] = io->GetOrigin(i);
      const std::vector<double> axis = io->GetDirection(i);
      for (unsigned int r = 0; r < used && r < axis.size(); ++r)
      {
        direction[3 * r + i] = axis[r];
      }
    }
    if (size[0] < 1 || size[1] < 1 || size[2] < 1)
    {
      throw Error("cannot read " + Quoted(path) + ": the header gives an empty image");
    }
    CheckGeometry(path, spacing, origin, direction);
    auto image = vtkSmartPointer<vtkImageData>::New();
    void* buffer =
      AllocateVolume(image, size, vtkType, io->GetNumberOfComponents(), path, memoryLimit);
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    image->SetDirectionMatrix(direction);

    if (announced > 0 &&
      announced !=
        static_cast<std::uint64_t>(image->GetPointData()->GetScalars()->GetNumberOfValues()))
    {
      throw Error("cannot read " + Quoted(path) + ": its sizes (" + std::to_string(announced) +
        " values) are not what ITK's NRRD reader makes of them (is the header's size right?)");
    }
    itk::ImageIORegion region(dimensions);
    for (unsigned int i = 0; i < dimensions; ++i)
    {
      region.SetIndex(i, 0);
      region.SetSize(i, io->GetDimensions(i));
    }
    io->SetIORegion(region);
    if (ext == ".nii" || ext == ".nii.gz")
    {
      CheckNiftiLength(path, ext, static_cast<std::uint64_t>(io->GetImageSizeInBytes()));
    }
    io->Read(buffer);
    if (cerr.Get().find("not read completely") != std::string::npos)
    {
      throw Error("cannot read " + Quoted(path) +
        ": truncated MetaImage file (its voxel data is "
        "shorter than the header says)");
    }
    return image;
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error("cannot read " + Quoted(path) + ": " + Reason(e));
  }
}

/// File names compared with digit runs as numbers: slice2 < slice10.
bool NaturalLess(const std::string& a, const std::string& b)
{
  size_t i = 0;
  size_t j = 0;
  while (i < a.size() && j < b.size())
  {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
      std::isdigit(static_cast<unsigned char>(b[j])))
    {
      size_t ie = i;
      size_t je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie])))
      {
        ++ie;
      }
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je])))
      {
        ++je;
      }
      std::string da = a.substr(i, ie - i);
      std::string db = b.substr(j, je - j);
      da.erase(0, std::min(da.find_first_not_of('0'), da.size()));
      db.erase(0, std::min(db.find_first_not_of('0'), db.size()));
      if (da.size() != db.size())
      {
        return da.size() < db.size();
      }
      if (da != db)
      {
        return da < db;
      }
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j])
    {
      return a[i] < b[j];
    }
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

struct SliceInfo
{
  std::uint64_t Width = 0;
  std::uint64_t Height = 0;
  itk::IOComponentEnum Component = itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  int Components = 0;

  std::string Describe() const
  {
    return std::to_string(this->Width) + "x" + std::to_string(this->Height) + ", " +
      std::to_string(this->Components) + " x " +
      itk::ImageIOBase::GetComponentTypeAsString(this->Component);
  }
  bool operator!=(const SliceInfo& o) const
  {
    return this->Width != o.Width || this->Height != o.Height || this->Component != o.Component ||
      this->Components != o.Components;
  }
};

/// A folder of 2D slices (natural order of names) -> one volume. Grey (1 component) or colour
/// (3); an alpha channel (2 or 4 components) is dropped.
vtkSmartPointer<vtkImageData> ReadStack(const fs::path& folder, std::vector<fs::path> files,
  const VolumeReadOptions& options, const Progress& progress)
{
  if (!options.StackSpacing)
  {
    throw ParameterError("--spacing: " + Quoted(folder) +
      " is a stack of 2D images, which has no spacing of its own; give it as --spacing sx,sy,sz "
      "(mm)");
  }
  const std::array<double, 3> spacing = *options.StackSpacing;
  for (double s : spacing)
  {
    if (!(s > 0.0))
    {
      throw ParameterError("--spacing: every spacing must be positive");
    }
  }
  std::sort(files.begin(), files.end(),
    [](const fs::path& a, const fs::path& b)
    { return NaturalLess(a.filename().string(), b.filename().string()); });

  QuietITK quiet;
  SliceInfo first;
  vtkSmartPointer<vtkImageData> image;
  char* target = nullptr;
  int outComponents = 0;
  size_t componentSize = 0;
  std::vector<char> scratch;
  const int slices = static_cast<int>(files.size());
  for (int k = 0; k < slices; ++k)
  {
    progress.Report(static_cast<double>(k) / slices);
    const fs::path& file = files[static_cast<size_t>(k)];
    itk::ImageIOBase::Pointer io = CreateImageIO(Extension(file));
    SliceInfo info;
    try
    {
      const std::string name = file.string();
      if (Extension(file) == ".bmp")
      {
        detail::CheckBMP(file);
      }
      if (Extension(file) == ".tif" || Extension(file) == ".tiff")
      {
        detail::CheckTIFF(file);
      }
      if (!io->CanReadFile(name.c_str()))
      {
        throw Error("cannot read slice " + Quoted(file) +
          ": not a readable image (damaged, truncated or another format)");
      }
      if (Extension(file) == ".png")
      {
        detail::CheckPNG(file);
      }
      io->SetFileName(name);
      io->ReadImageInformation();
      if (io->GetNumberOfDimensions() > 2 &&
        (io->GetNumberOfDimensions() > 3 || io->GetDimensions(2) > 1))
      {
        throw Error("slice " + Quoted(file) + " is not a 2D image");
      }
      info.Width = io->GetDimensions(0);
      info.Height = io->GetNumberOfDimensions() > 1 ? io->GetDimensions(1) : 1;
      info.Component = io->GetComponentType();
      info.Components = static_cast<int>(io->GetNumberOfComponents());
      if (k == 0)
      {
        first = info;
        const int vtkType = ToVTKType(info.Component);
        if (vtkType < 0 || info.Components < 1 || info.Components > 4)
        {
          throw Error("slice " + Quoted(file) + " has an unsupported pixel type (" +
            info.Describe() + "); slices must be grey or RGB");
        }
        outComponents = info.Components >= 3 ? 3 : 1;
        componentSize = static_cast<size_t>(vtkDataArray::GetDataTypeSize(vtkType));
        image = vtkSmartPointer<vtkImageData>::New();
        target = static_cast<char*>(
          AllocateVolume(image, { info.Width, info.Height, static_cast<std::uint64_t>(slices) },
            vtkType, static_cast<std::uint64_t>(outComponents), folder, options.MemoryLimit));
        image->SetSpacing(spacing.data());
        image->SetOrigin(options.StackOrigin.data());
      }
      else if (info != first)
      {
        throw Error("slice " + Quoted(file) + " is " + info.Describe() + " but the first slice " +
          Quoted(files.front().filename()) + " is " + first.Describe() +
          "; every slice of a stack must have the same size and type");
      }
      itk::ImageIORegion region(io->GetNumberOfDimensions());
      for (unsigned int i = 0; i < io->GetNumberOfDimensions(); ++i)
      {
        region.SetIndex(i, 0);
        region.SetSize(i, io->GetDimensions(i));
      }
      io->SetIORegion(region);
      const size_t pixels = static_cast<size_t>(info.Width) * static_cast<size_t>(info.Height);
      char* slice = target + static_cast<size_t>(k) * pixels * outComponents * componentSize;
      if (info.Components == outComponents)
      {
        io->Read(slice);
      }
      else
      {
        const size_t inPixel = componentSize * static_cast<size_t>(info.Components);
        const size_t outPixel = componentSize * static_cast<size_t>(outComponents);
        scratch.resize(pixels * inPixel);
        io->Read(scratch.data());
        for (size_t p = 0; p < pixels; ++p)
        {
          std::memcpy(slice + p * outPixel, scratch.data() + p * inPixel, outPixel);
        }
      }
    }
    catch (const itk::ExceptionObject& e)
    {
      throw Error("cannot read slice " + Quoted(file) + ": " + Reason(e));
    }
  }
  if (first.Components == 2 || first.Components == 4)
  {
    log::Info("stack " + Quoted(folder) + ": the slices' alpha channel was dropped");
  }
  progress.Report(1.0);
  return image;
}

/// ITK's series reader takes the spacing of the first two slices for the whole series and
/// only warns (a warning Lumen keeps off the console) when a slice is missing or the spacing
/// changes; the volume would then be silently distorted. The slices' positions along the
/// normal must step evenly; the message names the first gap.
void CheckSliceSpacing(const fs::path& folder, const std::vector<std::string>& files,
  const std::vector<itk::MetaDataDictionary*>& dictionaries, const double normal[3])
{
  std::vector<double> position;
  for (size_t k = 0; k < files.size() && k < dictionaries.size(); ++k)
  {
    std::string text;
    double x[3];
    if (!dictionaries[k] || !itk::ExposeMetaData<std::string>(*dictionaries[k], "0020|0032", text))
    {
      return; // no Image Position (Patient): nothing to compare
    }
    std::replace(text.begin(), text.end(), '\\', ' ');
    std::istringstream words(text);
    if (!(words >> x[0] >> x[1] >> x[2]))
    {
      return;
    }
    position.push_back(x[0] * normal[0] + x[1] * normal[1] + x[2] * normal[2]);
  }
  if (position.size() < 3)
  {
    return;
  }
  std::vector<size_t> order(position.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::sort(
    order.begin(), order.end(), [&](size_t a, size_t b) { return position[a] < position[b]; });
  for (size_t k = 1; k < order.size(); ++k)
  {
    if (std::abs(position[order[k]] - position[order[k - 1]]) < 1e-3)
    {
      throw Error("cannot read the DICOM series in " + Quoted(folder) + ": " +
        fs::path(files[order[k - 1]]).filename().string() + " and " +
        fs::path(files[order[k]]).filename().string() +
        " are slices at the same position (a duplicate slice, or two series with one UID)");
    }
  }
  const double first = std::abs(position[1] - position[0]);
  for (size_t k = 1; k < position.size(); ++k)
  {
    const double step = std::abs(position[k] - position[k - 1]);
    if (std::abs(step - first) <= std::max(0.01, 0.01 * first))
    {
      continue;
    }
    std::ostringstream s;
    s << std::setprecision(3);
    const std::string between = std::to_string(k) + " and " + std::to_string(k + 1) + " (" +
      fs::path(files[k - 1]).filename().string() + ", " + fs::path(files[k]).filename().string() +
      ")";
    if (first < 1e-6 || step < 1e-6)
    {
      s << "slices " << (first < 1e-6 ? std::string("1 and 2") : between)
        << " are at the same position";
    }
    else
    {
      s << "slice spacing jumps from " << first << " to " << step << " mm between slice "
        << between;
    }
    throw Error("cannot read the DICOM series in " + Quoted(folder) + ": " + s.str() +
      "; a slice is missing or the series is not evenly spaced, and Lumen reads evenly spaced "
      "series only");
  }
}

template <class TPixel>
vtkSmartPointer<vtkImageData> ReadSeries(const fs::path& folder, itk::GDCMImageIO* dicomIO,
  const std::vector<std::string>& files, const Progress& progress)
{
  using ReaderType = itk::ImageSeriesReader<itk::Image<TPixel, 3>>;
  auto reader = ReaderType::New();
  reader->SetImageIO(dicomIO);
  reader->SetFileNames(files);
  bool cancelled = false;
  reader->AddObserver(itk::ProgressEvent(),
    [&](const itk::EventObject&)
    {
      if (progress.IsCancelled())
      {
        cancelled = true;
        reader->AbortGenerateDataOn();
        return;
      }
      progress.Report(reader->GetProgress());
    });
  try
  {
    reader->Update();
  }
  catch (const itk::ProcessAborted&)
  {
    throw CancelledError();
  }
  if (cancelled)
  {
    throw CancelledError();
  }
  const auto& direction = reader->GetOutput()->GetDirection();
  const double normal[3] = { direction[0][2], direction[1][2], direction[2][2] };
  CheckSliceSpacing(folder, files, *reader->GetMetaDataDictionaryArray(), normal);
  vtkSmartPointer<vtkImageData> image = ITKToVTK<TPixel>(reader->GetOutput());
  CheckGeometry(
    folder, image->GetSpacing(), image->GetOrigin(), image->GetDirectionMatrix()->GetData());
  return image;
}

/// The series of a checked DICOM folder, read by GDCM through ITK (in the child process).
vtkSmartPointer<vtkImageData> ReadDicomSeries(
  const fs::path& folder, const VolumeReadOptions& options, const Progress& progress)
{
  QuietITK quiet;
  try
  {
    auto names = itk::GDCMSeriesFileNames::New();
    // Series are told apart by SeriesInstanceUID alone, so the UID a user passes to --series
    // is the one in the file (series details would append other tags to it).
    names->SetUseSeriesDetails(false);
    names->SetDirectory(folder.string());
    const std::vector<std::string> uids = names->GetSeriesUIDs();
    if (uids.empty())
    {
      throw Error("no DICOM series and no 2D slice images (PNG, JPEG, BMP, TIFF) in folder " +
        Quoted(folder));
    }
    std::string uid = options.SeriesUid;
    if (uid.empty())
    {
      if (uids.size() > 1)
      {
        std::string list;
        for (const std::string& u : uids)
        {
          list += (list.empty() ? "" : ", ") + u + " with " +
            std::to_string(names->GetFileNames(u).size()) + " slices";
        }
        throw Error("folder " + Quoted(folder) + " holds " + std::to_string(uids.size()) +
          " DICOM series (" + list + "); choose one with --series UID");
      }
      uid = uids.front();
    }
    else if (std::find(uids.begin(), uids.end(), uid) == uids.end())
    {
      std::string list;
      for (const std::string& u : uids)
      {
        list += (list.empty() ? "" : ", ") + u;
      }
      throw Error("--series: folder " + Quoted(folder) + " has no DICOM series '" + uid +
        "' (it has: " + list + ")");
    }
    const std::vector<std::string> files = names->GetFileNames(uid);
    if (files.empty())
    {
      throw Error("DICOM series '" + uid + "' in " + Quoted(folder) + " has no readable slices");
    }

    // The first slice's header tells the pixel type once rescale slope/intercept are applied.
    auto dicomIO = itk::GDCMImageIO::New();
    dicomIO->SetFileName(files.front());
    dicomIO->ReadImageInformation();
    const auto extent = [&](unsigned int i) -> std::uint64_t
    { return i < dicomIO->GetNumberOfDimensions() ? dicomIO->GetDimensions(i) : 1; };
    CheckVolumeSize({ extent(0), extent(1), extent(2) * files.size() },
      dicomIO->GetNumberOfComponents(), dicomIO->GetComponentSize(), folder, options.MemoryLimit);
    if (dicomIO->GetNumberOfComponents() == 3)
    {
      return ReadSeries<itk::RGBPixel<unsigned char>>(folder, dicomIO, files, progress);
    }
    if (dicomIO->GetNumberOfComponents() != 1)
    {
      throw Error("DICOM series in " + Quoted(folder) + " has " +
        std::to_string(dicomIO->GetNumberOfComponents()) +
        " components per pixel; Lumen reads grey and RGB");
    }
    switch (dicomIO->GetComponentType())
    {
      case itk::IOComponentEnum::FLOAT:
      case itk::IOComponentEnum::DOUBLE:
        return ReadSeries<float>(folder, dicomIO, files, progress);
      case itk::IOComponentEnum::UCHAR:
      case itk::IOComponentEnum::CHAR:
      case itk::IOComponentEnum::SHORT:
        // Signed, so CT comes out in HU (air near -1000).
        return ReadSeries<short>(folder, dicomIO, files, progress);
      default:
        return ReadSeries<int>(folder, dicomIO, files, progress);
    }
  }
  catch (const itk::ExceptionObject& e)
  {
    // ITK's words when GDCM cannot decode compressed pixel data (a damaged RLE or JPEG stream).
    const std::string reason = Reason(e);
    const bool undecodable =
      reason.find("Failed to change to Implicit Transfer Syntax") != std::string::npos;
    throw Error("cannot read the DICOM series in " + Quoted(folder) + ": " +
      (undecodable ? "its compressed pixel data cannot be decoded (GDCM: " + reason + ")"
                   : reason));
  }
}

/// Each file of the folder is checked for what GDCM is known to abort, hang or overrun on; GDCM
/// then reads the series in a child process, so an abort or crash on what the check does not
/// know ends that process and becomes an error naming the folder.
vtkSmartPointer<vtkImageData> ReadDicomFolder(
  const fs::path& folder, const VolumeReadOptions& options, const Progress& progress)
{
  // GDCM's scanner reads every file of the folder, hidden ones too; each is checked first (a
  // deflated data set inflated within the memory the volume may take).
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec))
  {
    if (entry.is_regular_file(ec))
    {
      detail::CheckDicom(entry.path(), options.MemoryLimit);
    }
  }
  return detail::ReadInChildProcess(
    "the DICOM series in " + Quoted(folder), "GDCM",
    [&](const Progress& read) { return ReadDicomSeries(folder, options, read); }, progress);
}

vtkSmartPointer<vtkImageData> ReadFolder(
  const fs::path& folder, const VolumeReadOptions& options, const Progress& progress)
{
  std::vector<fs::path> slices;
  bool anyFile = false;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec))
  {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.' || !entry.is_regular_file(ec))
    {
      continue;
    }
    anyFile = true;
    if (IsSliceExtension(Extension(entry.path())))
    {
      slices.push_back(entry.path());
    }
  }
  if (ec)
  {
    throw Error("cannot list folder " + Quoted(folder) + ": " + ec.message());
  }
  if (!anyFile)
  {
    throw Error("folder " + Quoted(folder) +
      " is empty (expected a DICOM series or a stack of 2D slice images)");
  }
  if (!slices.empty())
  {
    return ReadStack(folder, slices, options, progress);
  }
  return ReadDicomFolder(folder, options, progress);
}

/// MetaImage's and NIfTI's writers ignore a failed write (a full disk, a file size limit), so
/// the written file is checked: uncompressed voxel data must all be there, a .nii.gz's gzip
/// trailer must give the voxels' length.
void CheckWrittenVolume(
  const fs::path& staged, const fs::path& path, const std::string& ext, std::uint64_t dataBytes)
{
  const std::string full = " (is the folder writable and the disk not full?)";
  std::error_code ec;
  std::uint64_t written = 0;
  if (ext == ".nii" || ext == ".nii.gz")
  {
    try
    {
      CheckNiftiLength(staged, ext, dataBytes);
    }
    catch (const Error&)
    {
      throw Error("cannot write " + Quoted(DisplayPath(path)) + ": the file is incomplete" + full);
    }
    return;
  }
  if (ext == ".nrrd" || ext == ".nhdr")
  {
    return; // teem reports a short write itself
  }
  if (ext == ".mhd")
  {
    fs::path raw = staged;
    written = fs::file_size(raw.replace_extension(".raw"), ec);
  }
  else
  {
    written = fs::file_size(staged, ec);
  }
  if (ec || written < dataBytes)
  {
    throw Error("cannot write " + Quoted(DisplayPath(path)) + ": only " +
      std::to_string(ec ? 0 : written) + " of " + std::to_string(dataBytes) +
      " bytes of voxels were written" + full);
  }
}

} // namespace

vtkSmartPointer<vtkImageData> ReadVolume(
  const fs::path& path, const VolumeReadOptions& options, const Progress& progress)
{
  std::error_code ec;
  if (!fs::exists(path, ec))
  {
    throw Error("cannot read " + Quoted(path) + ": no such file or folder");
  }
  vtkSmartPointer<vtkImageData> image;
  if (fs::is_directory(path, ec))
  {
    image = ReadFolder(path, options, progress);
  }
  else
  {
    const std::string ext = Extension(path);
    if (!IsVolumeFileExtension(ext) && !IsSliceExtension(ext))
    {
      throw Error("cannot read " + Quoted(path) + ": unknown volume extension '" + ext +
        "' (volumes: a DICOM or slice folder, .nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, .png, "
        ".jpg, .bmp, .tif)");
    }
    image = ReadImageFile(path, ext, options.MemoryLimit);
  }
  progress.Report(1.0);
  return image;
}

void WriteVolume(vtkImageData* image, const fs::path& path)
{
  const std::string ext = Extension(path);
  if (!IsVolumeFileExtension(ext))
  {
    throw Error("cannot write " + Quoted(path) + ": unknown volume extension '" + ext +
      "' (write .nrrd, .nhdr, .mha, .mhd, .nii or .nii.gz)");
  }
  vtkDataArray* scalars = image ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars || image->GetNumberOfPoints() < 1)
  {
    throw Error("cannot write " + Quoted(path) + ": the volume has no voxel values");
  }
  const itk::IOComponentEnum component = ToITKType(scalars->GetDataType());
  if (component == itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE)
  {
    throw Error("cannot write " + Quoted(path) + ": unsupported voxel type " +
      scalars->GetDataTypeAsString());
  }
  const ImageGeometry geometry = GetGeometry(image);
  const int components = scalars->GetNumberOfComponents();

  OutputTransaction output(path.parent_path());
  const fs::path staged = output.Stage(path.filename().string());
  itk::ImageIOBase::Pointer io = CreateImageIO(ext);
  QuietITK quiet;
  try
  {
    io->SetNumberOfDimensions(3);
    itk::ImageIORegion region(3);
    for (unsigned int i = 0; i < 3; ++i)
    {
      io->SetDimensions(i, static_cast<itk::SizeValueType>(geometry.Size[i]));
      io->SetSpacing(i, geometry.Spacing[i]);
      io->SetOrigin(i, geometry.Origin[i]);
      std::vector<double> axis(3);
      for (unsigned int r = 0; r < 3; ++r)
      {
        axis[r] = geometry.Direction[3 * r + i];
      }
      io->SetDirection(i, axis);
      region.SetIndex(i, 0);
      region.SetSize(i, static_cast<itk::SizeValueType>(geometry.Size[i]));
    }
    io->SetComponentType(component);
    io->SetNumberOfComponents(static_cast<unsigned int>(components));
    if (components == 1)
    {
      io->SetPixelType(itk::IOPixelEnum::SCALAR);
    }
    else if (components == 3 && component == itk::IOComponentEnum::UCHAR)
    {
      io->SetPixelType(itk::IOPixelEnum::RGB);
    }
    else if (components == 4 && component == itk::IOComponentEnum::UCHAR)
    {
      io->SetPixelType(itk::IOPixelEnum::RGBA);
    }
    else
    {
      io->SetPixelType(itk::IOPixelEnum::VECTOR);
    }
    io->SetIORegion(region);
    io->SetUseCompression(ext == ".nii.gz");
    io->SetFileName(staged.string());
    io->Write(scalars->GetVoidPointer(0));
  }
  catch (const itk::ExceptionObject& e)
  {
    throw Error("cannot write " + Quoted(DisplayPath(path)) + ": " + Reason(e));
  }
  CheckWrittenVolume(staged, path, ext,
    static_cast<std::uint64_t>(scalars->GetNumberOfValues()) *
      static_cast<std::uint64_t>(scalars->GetDataTypeSize()));
  output.Commit();
}

bool IsVolumePath(const fs::path& path)
{
  std::error_code ec;
  if (fs::is_directory(path, ec))
  {
    return true;
  }
  const std::string ext = Extension(path);
  return IsVolumeFileExtension(ext) || IsSliceExtension(ext);
}

ImageGeometry GetGeometry(vtkImageData* image)
{
  ImageGeometry geometry;
  int extent[6];
  image->GetExtent(extent);
  double first[3];
  image->TransformIndexToPhysicalPoint(extent[0], extent[2], extent[4], first);
  const double* spacing = image->GetSpacing();
  const double* direction = image->GetDirectionMatrix()->GetData();
  for (int i = 0; i < 3; ++i)
  {
    geometry.Size[i] = std::max(0, extent[2 * i + 1] - extent[2 * i] + 1);
    geometry.Spacing[i] = spacing[i];
    geometry.Origin[i] = first[i];
  }
  std::copy_n(direction, 9, geometry.Direction.begin());
  return geometry;
}

void SetGeometry(vtkImageData* image, const ImageGeometry& geometry)
{
  int dimensions[3];
  image->GetDimensions(dimensions);
  if (dimensions[0] != geometry.Size[0] || dimensions[1] != geometry.Size[1] ||
    dimensions[2] != geometry.Size[2])
  {
    throw Error("SetGeometry: the image is " + std::to_string(dimensions[0]) + "x" +
      std::to_string(dimensions[1]) + "x" + std::to_string(dimensions[2]) +
      " but the geometry is " + std::to_string(geometry.Size[0]) + "x" +
      std::to_string(geometry.Size[1]) + "x" + std::to_string(geometry.Size[2]));
  }
  int extent[6];
  image->GetExtent(extent);
  image->SetExtent(0, extent[1] - extent[0], 0, extent[3] - extent[2], 0, extent[5] - extent[4]);
  image->SetSpacing(geometry.Spacing.data());
  image->SetOrigin(geometry.Origin.data());
  image->SetDirectionMatrix(geometry.Direction.data());
}

} // namespace io
} // namespace lumen
