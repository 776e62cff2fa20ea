// `lumen run`: the main job on the phantom and on a user's volume, reproducible from run.json.
#include "lumenTestSupport.h"

#include <nlohmann/json.hpp>

using lumen::test::ReadFileText;
using lumen::test::RunLumen;

TEST(CliRun, PhantomWritesEveryResultAndSaysWhere)
{
  lumen::test::ScratchFolder scratch;
  const auto out = scratch / "lumen-out";
  const auto r = RunLumen({ "run", "phantom", "--out", out.string(), "--size", "small" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  for (const char* name :
    { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp", "seeds.json", "run.json" })
  {
    EXPECT_TRUE(std::filesystem::exists(out / name)) << name;
  }
  EXPECT_NE(r.Out.find(out.string()), std::string::npos) << r.Out;
  const auto run = nlohmann::json::parse(ReadFileText(out / "run.json"));
  EXPECT_EQ(run["source"], "phantom");
  EXPECT_EQ(run["phantom"]["size"], "small");
}

TEST(CliRun, RunJsonReproducesTheRun)
{
  lumen::test::ScratchFolder scratch;
  const auto a = scratch / "a";
  const auto b = scratch / "b";
  ASSERT_EQ(RunLumen({ "run", "--out", a.string(), "--size", "small", "--seed", "7" }).ExitCode, 0);
  const auto r = RunLumen({ "run", "--config", (a / "run.json").string(), "--out", b.string() });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  EXPECT_EQ(ReadFileText(a / "volume.nrrd"), ReadFileText(b / "volume.nrrd"));
  EXPECT_EQ(ReadFileText(a / "run.json"), ReadFileText(b / "run.json"));
}

TEST(CliRun, RefusesToOverwriteItsOwnConfig)
{
  lumen::test::ScratchFolder scratch;
  const auto a = scratch / "a";
  ASSERT_EQ(RunLumen({ "run", "--out", a.string(), "--size", "small" }).ExitCode, 0);
  const std::string before = ReadFileText(a / "run.json");
  const auto r = RunLumen({ "run", "--config", (a / "run.json").string(), "--out", a.string(),
    "--seed", "99" });
  EXPECT_LUMEN_ERROR(r, 2, "run.json");
  EXPECT_EQ(ReadFileText(a / "run.json"), before);
}

TEST(CliRun, BadInputsAreOneLineAndWriteNothing)
{
  lumen::test::ScratchFolder scratch;
  const auto out = scratch / "out";
  EXPECT_LUMEN_ERROR(RunLumen({ "run", (scratch / "missing.nrrd").string(), "--out", out.string() }),
    1, "missing.nrrd");
  EXPECT_LUMEN_ERROR(RunLumen({ "run", "phantom", "--size", "huge", "--out", out.string() }), 2,
    "size");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "phantom", "--spacing", "1,2", "--out", out.string() }), 2, "--spacing");
  lumen::test::ScratchFolder configs;
  {
    std::ofstream(configs / "bad.json") << R"({"source": "phantom", "colour": "blue"})";
  }
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "--config", (configs / "bad.json").string(), "--out", out.string() }), 2,
    "colour");
  {
    std::ofstream(configs / "broken.json") << R"({"source": )";
  }
  EXPECT_LUMEN_ERROR(
    RunLumen({ "run", "--config", (configs / "broken.json").string(), "--out", out.string() }), 1,
    "broken.json");
  EXPECT_FALSE(std::filesystem::exists(out));
}
