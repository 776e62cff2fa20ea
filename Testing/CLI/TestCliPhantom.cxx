// `lumen phantom`: the five files, flags over --config, and one-line errors that write nothing.
#include "lumenTestSupport.h"

#include <nlohmann/json.hpp>

using lumen::test::CountFiles;
using lumen::test::ReadFileText;
using lumen::test::RunLumen;

TEST(CliPhantom, WritesTheFiveFilesAndSaysWhere)
{
  lumen::test::ScratchFolder scratch;
  const auto out = scratch / "phantom";
  const auto r = RunLumen({ "phantom", "--out", out.string(), "--seed", "7", "--fluid-level" });
  ASSERT_EQ(r.ExitCode, 0) << r.Err;
  for (const char* name :
    { "volume.nrrd", "truth-mask.nrrd", "truth-centerline.vtp", "seeds.json", "phantom.json" })
  {
    EXPECT_GT(std::filesystem::file_size(out / name), 100u) << name;
  }
  EXPECT_EQ(CountFiles(out), 5u);
  EXPECT_NE(r.Out.find(out.string()), std::string::npos) << r.Out;
  const auto parameters = nlohmann::json::parse(ReadFileText(out / "phantom.json"));
  EXPECT_EQ(parameters["seed"], 7);
  EXPECT_EQ(parameters["fluid_level"], true);
  EXPECT_EQ(parameters["size"], "small");
  const auto seeds = nlohmann::json::parse(ReadFileText(out / "seeds.json"));
  EXPECT_TRUE(seeds.contains("start"));
  EXPECT_TRUE(seeds.contains("end"));
  EXPECT_GE(seeds["seeds"].size(), 4u);
  // The info command reads what phantom wrote.
  const auto info = RunLumen({ "info", (out / "truth-mask.nrrd").string() });
  EXPECT_EQ(info.ExitCode, 0) << info.Err;
  EXPECT_NE(info.Out.find("96"), std::string::npos) << info.Out;
}

TEST(CliPhantom, ConfigReproducesAndFlagsOverrideIt)
{
  lumen::test::ScratchFolder scratch;
  const auto a = scratch / "a";
  const auto b = scratch / "b";
  const auto c = scratch / "c";
  ASSERT_EQ(
    RunLumen({ "phantom", "--out", a.string(), "--seed", "3", "--noise", "5" }).ExitCode, 0);
  const auto config = (a / "phantom.json").string();
  const auto rb = RunLumen({ "phantom", "--config", config, "--out", b.string() });
  ASSERT_EQ(rb.ExitCode, 0) << rb.Err;
  EXPECT_EQ(ReadFileText(a / "volume.nrrd"), ReadFileText(b / "volume.nrrd"));
  EXPECT_EQ(ReadFileText(a / "phantom.json"), ReadFileText(b / "phantom.json"));
  const auto rc = RunLumen({ "phantom", "--config", config, "--out", c.string(), "--seed", "4" });
  ASSERT_EQ(rc.ExitCode, 0) << rc.Err;
  EXPECT_NE(ReadFileText(a / "volume.nrrd"), ReadFileText(c / "volume.nrrd"));
  const auto parameters = nlohmann::json::parse(ReadFileText(c / "phantom.json"));
  EXPECT_EQ(parameters["seed"], 4);
  EXPECT_EQ(parameters["noise"], 5.0);
  // Never over its own input.
  const std::string before = ReadFileText(a / "phantom.json");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "phantom", "--config", config, "--out", a.string() }), 2, "phantom.json");
  EXPECT_EQ(ReadFileText(a / "phantom.json"), before);
}

TEST(CliPhantom, BadFlagsAreOneLineExitTwoAndWriteNothing)
{
  lumen::test::ScratchFolder scratch;
  const auto out = scratch / "out";
  const std::string o = out.string();
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--size", "huge" }), 2, "--size");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--modality", "mri" }), 2, "--modality");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--noise", "-1" }), 2, "--noise");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--noise", "loud" }), 2, "--noise");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--spacing", "1,2" }), 2, "--spacing");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--spacing", "1,x,2" }), 2, "--spacing");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--spacing", "0,1,1" }), 2, "--spacing");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "phantom", "--out", o, "--spacing", "0.1,0.1,0.1" }), 2, "--spacing");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--out", o, "--seed", "-3" }), 2, "--seed");
  EXPECT_LUMEN_ERROR(RunLumen({ "phantom", "--size", "small" }), 2, "--out");
  {
    std::ofstream(scratch / "bad.json") << R"({"size": "small", "colour": "blue"})";
  }
  EXPECT_LUMEN_ERROR(
    RunLumen({ "phantom", "--config", (scratch / "bad.json").string(), "--out", o }), 2, "colour");
  EXPECT_LUMEN_ERROR(
    RunLumen({ "phantom", "--config", (scratch / "missing.json").string(), "--out", o }), 1,
    "missing.json");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(CountFiles(scratch.path()), 1u) << "only bad.json";
}
