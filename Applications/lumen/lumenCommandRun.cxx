// (being written)
#include "lumenCli.h"
#include "lumenError.h"

lumen::cli::Command lumen::cli::AddRunCommand(CLI::App& parent)
{
  Command command;
  command.App = parent.add_subcommand("run", "(being written)");
  command.Run = [] { throw lumen::Error("run: not built yet"); };
  return command;
}
