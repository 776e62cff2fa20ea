// (being written)
#include "lumenCli.h"
#include "lumenError.h"

lumen::cli::Command lumen::cli::AddPhantomCommand(CLI::App& parent)
{
  Command command;
  command.App = parent.add_subcommand("phantom", "(being written)");
  command.Run = [] { throw lumen::Error("phantom: not built yet"); };
  return command;
}
