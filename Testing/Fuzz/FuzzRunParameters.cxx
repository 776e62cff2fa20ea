// run.json as `--config` reads it: the whole run's parameters and each stage's section on its
// own. Parameters that are read and valid must survive being saved and read again, as a run's
// saved run.json is read back to reproduce it.
#include "lumenFuzzSupport.h"
#include "lumenRunParameters.h"

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  lumen::fuzz::Quiet();
  return 0;
}

namespace
{
template <class P>
void ReadStage(const std::filesystem::path& file, const char* section)
{
  try
  {
    const P p = lumen::pipeline::ReadStageParameters<P>(file, section);
    lumen::ValidateFromFile(p, section);
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  lumen::fuzz::ScratchFolder scratch;
  const std::filesystem::path file = scratch.Write("run.json", data, size);
  using lumen::pipeline::RunParameters;
  bool valid = false;
  RunParameters p;
  try
  {
    p = RunParameters::FromJson(lumen::ReadJsonFile(file), file.string());
    p.Validate();
    valid = true;
  }
  catch (const lumen::Error& e)
  {
    lumen::fuzz::CheckRefusal(e);
  }
  if (valid)
  {
    // Throws (and so fails the run) when what was accepted cannot be read back.
    const RunParameters again = RunParameters::FromJson(p.ToJson(), "saved");
    again.Validate();
    if (again.ToJson() != p.ToJson())
    {
      std::fprintf(stderr, "lumen-fuzz: run parameters change when saved and read back\n");
      std::abort();
    }
  }
  ReadStage<lumen::segmentation::SegmentationParameters>(file, "segmentation");
  ReadStage<lumen::surface::SurfaceParameters>(file, "surface");
  ReadStage<lumen::path::PathParameters>(file, "path");
  ReadStage<lumen::texture::TextureStageParameters>(file, "texture");
  return 0;
}
