// (being written)
#include "lumenCli.h"
#include "lumenError.h"

lumen::cli::Command lumen::cli::AddConvertCommand(CLI::App& parent)
{
  Command command;
  command.App = parent.add_subcommand("convert", "(being written)");
  command.Run = [] { throw lumen::Error("convert: not built yet"); };
  return command;
}
