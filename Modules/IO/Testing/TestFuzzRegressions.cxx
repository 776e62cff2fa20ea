// The inputs the fuzz targets (Testing/Fuzz) found to crash a reader, kept in the seed corpus as
// Testing/Fuzz/corpus/<reader>/regression-*, read by the normal build: each must now be refused
// with one lumen::Error of one line naming the file (or read), with no crash and no abort.
#include "lumenError.h"
#include "lumenTestSupport.h"
#include "lumenVolumeIO.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

namespace fs = std::filesystem;

TEST(FuzzRegressions, VolumeFilesThatCrashedAreRefusedOnOneLine)
{
  const fs::path corpus = fs::path(LUMEN_DATA_DIR) / ".." / "Testing" / "Fuzz" / "corpus";
  const std::map<std::string, std::string> extensions = { { "nrrd", ".nrrd" },
    { "metaimage", ".mha" }, { "nifti", ".nii" } };
  lumen::test::ScratchFolder scratch;
  int inputs = 0;
  for (const auto& [reader, ext] : extensions)
  {
    for (const fs::directory_entry& entry : fs::directory_iterator(corpus / reader))
    {
      if (entry.path().filename().string().rfind("regression-", 0) != 0)
      {
        continue;
      }
      SCOPED_TRACE(entry.path().filename().string());
      const fs::path input = scratch / (entry.path().stem().string() + ext);
      fs::copy_file(entry.path(), input, fs::copy_options::overwrite_existing);
      ++inputs;
      try
      {
        lumen::io::ReadVolume(input);
      }
      catch (const lumen::Error& e)
      {
        const std::string message = e.what();
        EXPECT_NE(message.find(input.filename().string()), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      }
    }
  }
  // The NIfTI header with a NaN in its sform (vnl's SVD aborted on it).
  EXPECT_GE(inputs, 1);
}

TEST(FuzzRegressions, NiftiWithANaNSformIsRefused)
{
  const fs::path input = fs::path(LUMEN_DATA_DIR) / ".." / "Testing" / "Fuzz" / "corpus" / "nifti" /
    "regression-nan-sform.nii";
  lumen::test::ScratchFolder scratch;
  fs::copy_file(input, scratch / "nan-sform.nii");
  try
  {
    lumen::io::ReadVolume(scratch / "nan-sform.nii");
    ADD_FAILURE() << "read";
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("NaN or infinite"), std::string::npos) << e.what();
  }
}
