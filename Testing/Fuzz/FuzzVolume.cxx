// A volume file read through lumen::io::ReadVolume: its header goes to the library's ImageIO
// (NRRD, MetaImage, NIfTI: LUMEN_FUZZ_EXTENSION), Lumen sizes the buffer from it and reads the
// voxels. With LUMEN_FUZZ_FOLDER the file is the one file of a folder (a DICOM series). The
// memory limit is small, so a header announcing a large volume is refused, not allocated.
#include "lumenFuzzSupport.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  lumen::fuzz::Quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  lumen::fuzz::ScratchFolder scratch;
  const std::filesystem::path file =
    scratch.Write(std::string("input") + LUMEN_FUZZ_EXTENSION, data, size);
  lumen::io::VolumeReadOptions options;
  options.MemoryLimit = 64u << 20;
  try
  {
#ifdef LUMEN_FUZZ_FOLDER
    vtkSmartPointer<vtkImageData> volume = lumen::io::ReadVolume(scratch.Get(), options);
#else
    vtkSmartPointer<vtkImageData> volume = lumen::io::ReadVolume(file, options);
#endif
    volume->GetScalarRange();
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
  return 0;
}
