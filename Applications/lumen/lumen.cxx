// lumen: the command-line front end of Lumen. Every subcommand calls the same library functions
// the viewer does. Exit codes: 0 success, 2 usage error, 1 processing error, 128 + the signal for
// a run stopped by SIGINT or SIGTERM; an error is one "lumen: error: ..." line on stderr naming
// the file or parameter.
#include "lumenCli.h"
#include "lumenError.h"
#include "lumenInterrupt.h"
#include "lumenLog.h"
#include "lumenMemory.h"

#include <iostream>
#include <vector>

namespace
{
int Fail(int code, const std::string& message)
{
  std::string line = message;
  for (char& c : line)
  {
    if (c == '\n' || c == '\r')
    {
      c = ' ';
    }
  }
  std::cerr << "lumen: error: " << line << std::endl;
  return code;
}
} // namespace

int main(int argc, char** argv)
{
  // The stages free and allocate buffers of tens to hundreds of MB in turn: keep them for reuse.
  lumen::RetainFreedMemory();
  CLI::App app{ "Lumen: from a CT or colour cryosection volume to a flight inside the organ." };
  app.name("lumen");
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", std::string("lumen ") + LUMEN_VERSION);
  bool quiet = false;
  bool verbose = false;
  app.add_flag("-q,--quiet", quiet, "Print only errors (no progress, no warnings)");
  app.add_flag("-v,--verbose", verbose, "Print debugging messages");
  app.footer("Run 'lumen <command> --help' for a command's options and an example.");
  // -q and -v are also accepted after the subcommand (lumen convert a b -q).
  app.fallthrough();

  std::vector<lumen::cli::Command> commands;
  // In pipeline order, as `lumen --help` lists them.
  commands.push_back(lumen::cli::AddRunCommand(app));
  commands.push_back(lumen::cli::AddPhantomCommand(app));
  commands.push_back(lumen::cli::AddInfoCommand(app));
  commands.push_back(lumen::cli::AddConvertCommand(app));
  commands.push_back(lumen::cli::AddSegmentCommand(app));
  commands.push_back(lumen::cli::AddSurfaceCommand(app));
  commands.push_back(lumen::cli::AddPathCommand(app));
  commands.push_back(lumen::cli::AddTextureCommand(app));
  commands.push_back(lumen::cli::AddEvaluateCommand(app));
  commands.push_back(lumen::cli::AddRenderCommand(app));
  commands.push_back(lumen::cli::AddCoverageCommand(app));
  commands.push_back(lumen::cli::AddSweepCommand(app));
  commands.push_back(lumen::cli::AddBenchCommand(app));

  if (argc > 1 && argv[1][0] != '-')
  {
    std::string known;
    bool found = false;
    for (const lumen::cli::Command& command : commands)
    {
      known += (known.empty() ? "" : ", ") + command.App->get_name();
      found = found || command.App->get_name() == argv[1];
    }
    if (!found)
    {
      return Fail(2, std::string("unknown command '") + argv[1] + "' (commands: " + known + ")");
    }
  }

  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    if (e.get_exit_code() == 0)
    {
      return app.exit(e); // --help, --version
    }
    return Fail(2, std::string(e.what()) + " (see 'lumen --help')");
  }

  lumen::log::SetLevel(quiet ? lumen::log::Level::Quiet
                             : (verbose ? lumen::log::Level::Debug : lumen::log::Level::Info));

  for (const lumen::cli::Command& command : commands)
  {
    if (!command.App->parsed())
    {
      continue;
    }
    try
    {
      command.Run();
      return 0;
    }
    catch (const lumen::cli::Interrupted& e)
    {
      std::cerr << "lumen: " << e.what() << std::endl;
      return e.GetExitCode();
    }
    catch (const lumen::ParameterError& e)
    {
      return Fail(2, lumen::cli::DescribeParameterError(command.App, e));
    }
    catch (const std::bad_alloc&)
    {
      return Fail(1, "out of memory");
    }
    catch (const std::exception& e)
    {
      return Fail(1, e.what());
    }
  }
  return Fail(2, "no command given (see 'lumen --help')");
}
