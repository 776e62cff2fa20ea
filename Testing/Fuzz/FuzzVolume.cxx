// A volume file read through lumen::io::ReadVolume: its header goes to the library's ImageIO
// (NRRD, MetaImage, NIfTI: LUMEN_FUZZ_EXTENSION), Lumen sizes the buffer from it and reads the
// voxels. With LUMEN_FUZZ_FOLDER the file is the one file of a folder (a DICOM series). The
// memory limit is small, so a header announcing a large volume is refused, not allocated. GDCM
// reads a DICOM series in a child process (lumenChildProcessRead.h), whose abort on a file the
// check before it lets through is a one-line error.
#include "lumenFuzzSupport.h"
#include "lumenVolumeIO.h"

#include <vtkImageData.h>

#include <cstdio>
#include <cstring>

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
#ifdef LUMEN_FUZZ_FOLDER
    // GDCM reads in a child process: its abort or crash is an error here, but a child that
    // exits without a result was ended by a sanitizer's report (in Lumen's code or at GDCM's
    // calls into the C library) or by libFuzzer's memory limit, a finding as in this process.
    if (std::strstr(e.what(), "reading process ended without a result"))
    {
      std::fprintf(stderr, "lumen-fuzz: %s\n", e.what());
      std::abort();
    }
#endif
  }
  return 0;
}
