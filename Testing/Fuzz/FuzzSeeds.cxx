// seeds.json as `lumen segment --seeds` reads it: the file parsed, its seeds read, and the
// segmentation parameters holding them validated.
#include "lumenFuzzSupport.h"
#include "lumenJson.h"
#include "lumenSegmentation.h"

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  lumen::fuzz::Quiet();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  lumen::fuzz::ScratchFolder scratch;
  const std::filesystem::path file = scratch.Write("seeds.json", data, size);
  using lumen::segmentation::SegmentationParameters;
  try
  {
    SegmentationParameters p;
    p.Seeds = SegmentationParameters::SeedsFromJson(lumen::ReadJsonFile(file), file.string());
    p.Validate();
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
  return 0;
}
