// A folder of 2D slices read as one volume: the first byte picks the slices' format and how
// many copies of the rest of the input the folder holds (1 to 4), the rest is each slice.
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
  if (size < 1)
  {
    return 0;
  }
  static const char* const Extensions[] = { ".png", ".bmp", ".tif", ".jpg" };
  const char* ext = Extensions[data[0] & 3];
  const int slices = 1 + ((data[0] >> 2) & 3);
  lumen::fuzz::ScratchFolder scratch;
  for (int k = 0; k < slices; ++k)
  {
    scratch.Write("slice" + std::to_string(k) + ext, data + 1, size - 1);
  }
  lumen::io::VolumeReadOptions options;
  options.StackSpacing = std::array<double, 3>{ 0.5, 0.5, 1.0 };
  options.MemoryLimit = 64u << 20;
  try
  {
    vtkSmartPointer<vtkImageData> volume = lumen::io::ReadVolume(scratch.Get(), options);
    volume->GetScalarRange();
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
  return 0;
}
