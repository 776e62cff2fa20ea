// A volume's buffer is sized from what its header announces, in one place (CheckVolumeSize in
// lumenVolumeIO.cxx): a dimension that does not fit VTK's int extent, a product that does not fit
// in 64 bits and a volume larger than the memory available are each refused with one error
// naming the file, before anything is allocated, in every format and for a stack of slices.
#include "lumenError.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

using lumen::test::ScratchFolder;

namespace
{
void WriteBytes(const std::filesystem::path& path, const std::string& bytes)
{
  std::ofstream stream(path, std::ios::binary);
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A raw NRRD of `type` with the given `sizes` line, followed by `dataBytes` bytes of voxels.
std::string Nrrd(const std::string& sizes, const std::string& type, size_t dataBytes)
{
  return "NRRD0004\ntype: " + type + "\ndimension: 3\nsizes: " + sizes +
    "\nendian: little\nencoding: raw\n\n" + std::string(dataBytes, '\x7f');
}

/// A NIfTI-1 header (int16 voxels) announcing nx x ny x nz, followed by 64 bytes of voxels.
std::string Nifti(std::int16_t nx, std::int16_t ny, std::int16_t nz)
{
  std::string bytes(352 + 64, '\0');
  const auto put16 = [&](size_t at, std::int16_t v) { std::memcpy(&bytes[at], &v, 2); };
  const auto put32 = [&](size_t at, std::int32_t v) { std::memcpy(&bytes[at], &v, 4); };
  const auto putF = [&](size_t at, float v) { std::memcpy(&bytes[at], &v, 4); };
  put32(0, 348);
  const std::int16_t dim[8] = { 3, nx, ny, nz, 1, 1, 1, 1 };
  for (int i = 0; i < 8; ++i)
  {
    put16(40 + 2 * static_cast<size_t>(i), dim[i]);
  }
  put16(70, 4);  // datatype: int16
  put16(72, 16); // bitpix
  for (int i = 0; i < 8; ++i)
  {
    putF(76 + 4 * static_cast<size_t>(i), 1.0f);
  }
  putF(108, 352.0f); // vox_offset
  std::memcpy(&bytes[344], "n+1", 4);
  return bytes;
}

/// Reads `path` expecting one lumen::Error of one line that names the file and contains `reason`.
void ExpectRefused(const std::filesystem::path& path, const std::string& reason,
  const lumen::io::VolumeReadOptions& options = {})
{
  lumen::test::ExpectRefused([&] { lumen::io::ReadVolume(path, options); }, path, reason);
}
} // namespace

TEST(VolumeSize, HugeVolumeInASmallHeaderIsRefusedBeforeAllocating)
{
  ScratchFolder scratch;
  // 2e15 bytes announced by a 100-byte NRRD, a 70 TB NIfTI and a 16 TB MetaImage.
  WriteBytes(scratch / "huge.nrrd", Nrrd("100000 100000 100000", "short", 16));
  WriteBytes(scratch / "huge.nii", Nifti(32767, 32767, 32767));
  WriteBytes(scratch / "huge.mha",
    "ObjectType = Image\nNDims = 3\nDimSize = 20000 20000 20000\nElementType = MET_USHORT\n"
    "ElementDataFile = LOCAL\n" +
      std::string(64, '\0'));
  for (const char* name : { "huge.nrrd", "huge.nii", "huge.mha" })
  {
    SCOPED_TRACE(name);
    ExpectRefused(scratch / name, "GB of memory available");
  }
}

TEST(VolumeSize, DimensionBeyondIntIsRefusedNotTruncated)
{
  ScratchFolder scratch;
  // 2^32 + 2 voxels in x: cast to int it reads as 2, a 2-byte buffer for 2^32 + 2 bytes of data.
  WriteBytes(scratch / "wide.nrrd", Nrrd("4294967298 1 1", "uchar", 64));
  ExpectRefused(scratch / "wide.nrrd", "sizes 4294967298 1 1");
  ExpectRefused(scratch / "wide.nrrd", "more than any memory can hold");
  // Each dimension fits an int, their product does not fit in 64 bits.
  WriteBytes(scratch / "cube.nrrd", Nrrd("2147483647 2147483647 2147483647", "short", 64));
  ExpectRefused(scratch / "cube.nrrd", "more than any memory can hold");
}

TEST(VolumeSize, MemoryLimitIsHeldExactly)
{
  ScratchFolder scratch;
  // 8 x 8 x 8 voxels of 2 bytes: 1024 bytes of voxels.
  WriteBytes(scratch / "small.nrrd", Nrrd("8 8 8", "short", 1024));
  lumen::io::VolumeReadOptions options;
  options.MemoryLimit = 1023;
  ExpectRefused(scratch / "small.nrrd", "more than the", options);
  options.MemoryLimit = 1024;
  vtkSmartPointer<vtkImageData> volume = lumen::io::ReadVolume(scratch / "small.nrrd", options);
  int dimensions[3];
  volume->GetDimensions(dimensions);
  EXPECT_EQ(dimensions[0] * dimensions[1] * dimensions[2], 512);
  EXPECT_EQ(volume->GetPointData()->GetScalars()->GetDataTypeSize(), 2);
}

TEST(VolumeSize, StackIsSizedByItsFirstSliceAndTheSliceCount)
{
  ScratchFolder scratch;
  const std::filesystem::path folder = scratch / "stack";
  std::filesystem::create_directories(folder);
  for (int k = 0; k < 3; ++k)
  {
    vtkNew<vtkImageData> slice;
    slice->SetDimensions(5, 4, 1);
    slice->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    slice->GetPointData()->GetScalars()->Fill(10.0 * k);
    vtkNew<vtkPNGWriter> writer;
    writer->SetInputData(slice);
    writer->SetFileName((folder / ("s" + std::to_string(k) + ".png")).string().c_str());
    writer->Write();
  }
  lumen::io::VolumeReadOptions options;
  options.StackSpacing = std::array<double, 3>{ 1.0, 1.0, 2.0 };
  options.MemoryLimit = 59; // 5 x 4 x 3 bytes
  ExpectRefused(folder, "5x4x3 voxels of 1 x 1 bytes", options);
  options.MemoryLimit = 60;
  vtkSmartPointer<vtkImageData> volume = lumen::io::ReadVolume(folder, options);
  EXPECT_EQ(volume->GetNumberOfPoints(), 60);
  EXPECT_EQ(volume->GetPointData()->GetScalars()->GetRange()[1], 20.0);
}
