// The command line's contract, whatever the subcommand: help with an example, exit code 2 and
// one error line for a usage error.
#include "lumenTestSupport.h"

using lumen::test::RunLumen;

TEST(CliGeneral, HelpListsEveryCommandAndExitsZero)
{
  const auto r = RunLumen({ "--help" });
  EXPECT_EQ(r.ExitCode, 0) << r.Err;
  for (const char* command : { "run", "phantom", "info", "convert", "render" })
  {
    EXPECT_NE(r.Out.find(command), std::string::npos) << command << " missing from:\n" << r.Out;
  }
}

TEST(CliGeneral, EverySubcommandHasHelpWithAnExample)
{
  for (const char* command : { "run", "phantom", "info", "convert", "render" })
  {
    const auto r = RunLumen({ command, "--help" });
    EXPECT_EQ(r.ExitCode, 0) << command << ": " << r.Err;
    EXPECT_NE(r.Out.find("Example:"), std::string::npos) << command << ":\n" << r.Out;
    EXPECT_NE(r.Out.find(std::string("lumen ") + command), std::string::npos) << r.Out;
  }
}

TEST(CliGeneral, UsageErrorsExitTwoWithOneLine)
{
  EXPECT_LUMEN_ERROR(RunLumen({}), 2, "subcommand");
  EXPECT_LUMEN_ERROR(RunLumen({ "fly-to-the-moon" }), 2, "fly-to-the-moon");
  EXPECT_LUMEN_ERROR(RunLumen({ "info", "volume.nrrd", "--no-such-flag" }), 2, "--no-such-flag");
}

TEST(CliGeneral, VersionPrintsTheVersion)
{
  const auto r = RunLumen({ "--version" });
  EXPECT_EQ(r.ExitCode, 0);
  EXPECT_NE(r.Out.find("lumen "), std::string::npos) << r.Out;
}

TEST(CliGeneral, QuietAndVerboseAlsoAfterTheSubcommand)
{
  lumen::test::ScratchFolder scratch;
  const auto quiet = RunLumen(
    { "convert", (scratch / "missing.nrrd").string(), (scratch / "out.nrrd").string(), "-q" });
  EXPECT_LUMEN_ERROR(quiet, 1, "missing.nrrd");
  const auto phantom = RunLumen({ "phantom", "--out", (scratch / "p").string(), "-q" });
  EXPECT_EQ(phantom.ExitCode, 0) << phantom.Err;
  EXPECT_TRUE(phantom.Err.empty()) << phantom.Err; // no progress lines
  const auto verbose = RunLumen({ "phantom", "--out", (scratch / "v").string(), "--verbose" });
  EXPECT_EQ(verbose.ExitCode, 0) << verbose.Err;
}
