// (being written)
#include "lumenCli.h"
#include "lumenError.h"

lumen::cli::Command lumen::cli::AddInfoCommand(CLI::App& parent)
{
  Command command;
  command.App = parent.add_subcommand("info", "(being written)");
  command.Run = [] { throw lumen::Error("info: not built yet"); };
  return command;
}
