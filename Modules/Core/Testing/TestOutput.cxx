#include "lumenError.h"
#include "lumenOutput.h"
#include "lumenTestSupport.h"

#include <fstream>

namespace fs = std::filesystem;

namespace
{
void WriteText(const fs::path& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary) << text;
}
} // namespace

TEST(Output, CommitMovesEveryStagedFileAndLeavesNoStaging)
{
  lumen::test::ScratchFolder scratch;
  const fs::path folder = scratch / "results";
  {
    lumen::OutputTransaction output(folder);
    // A two-file format keeps its own names: the header still finds its data after the move.
    WriteText(output.Stage("volume.mhd"), "ElementDataFile = volume.raw\n");
    WriteText(output.Stage("volume.raw").parent_path() / "volume.raw", "data");
    EXPECT_FALSE(fs::exists(folder / "volume.mhd"));
    output.Commit();
  }
  EXPECT_EQ(lumen::test::ReadFileText(folder / "volume.mhd"), "ElementDataFile = volume.raw\n");
  EXPECT_EQ(lumen::test::ReadFileText(folder / "volume.raw"), "data");
  EXPECT_EQ(lumen::test::CountFiles(folder), 2u);
  for (const auto& entry : fs::directory_iterator(folder))
  {
    EXPECT_EQ(entry.path().filename().string().find(".lumen-staging"), std::string::npos);
  }
}

TEST(Output, FailureBeforeCommitKeepsThePreviousResultAndRemovesNewFolder)
{
  lumen::test::ScratchFolder scratch;
  WriteText(scratch / "mask.nrrd", "old");
  try
  {
    lumen::OutputTransaction output(scratch.path());
    WriteText(output.Stage("mask.nrrd"), "new, half written");
    throw lumen::Error("writer failed");
  }
  catch (const lumen::Error&)
  {
  }
  EXPECT_EQ(lumen::test::ReadFileText(scratch / "mask.nrrd"), "old");
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 1u);

  const fs::path fresh = scratch / "fresh" / "deeper";
  {
    lumen::OutputTransaction output(fresh);
    WriteText(output.Stage("a.txt"), "x");
  }
  EXPECT_FALSE(fs::exists(fresh));
}

TEST(Output, RefusesToStageOverAnInput)
{
  lumen::test::ScratchFolder scratch;
  WriteText(scratch / "volume.nrrd", "input");
  lumen::OutputTransaction output(scratch.path(), { scratch / "volume.nrrd" });
  EXPECT_THROW(output.Stage("volume.nrrd"), lumen::ParameterError);
  EXPECT_NO_THROW(output.Stage("other.nrrd"));
  // The same file through another spelling of its path.
  EXPECT_THROW(lumen::CheckOutputNotInput(scratch.path() / "." / "volume.nrrd",
                 { scratch / "volume.nrrd" }),
    lumen::ParameterError);
  EXPECT_EQ(lumen::test::ReadFileText(scratch / "volume.nrrd"), "input");
}

TEST(Output, RefusesAFileWhereTheFolderShouldBe)
{
  lumen::test::ScratchFolder scratch;
  WriteText(scratch / "taken", "x");
  EXPECT_THROW(lumen::OutputTransaction(scratch / "taken"), lumen::Error);
}

TEST(Output, WriteTextFileIsWholeOrNothing)
{
  lumen::test::ScratchFolder scratch;
  lumen::WriteTextFile(scratch / "a.json", "{}\n");
  EXPECT_EQ(lumen::test::ReadFileText(scratch / "a.json"), "{}\n");
  EXPECT_EQ(lumen::test::CountFiles(scratch.path()), 1u);
}
