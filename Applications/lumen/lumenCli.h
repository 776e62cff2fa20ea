// The `lumen` command line: each subcommand lives in its own lumenCommand<Name>.cxx, adds its
// options to the CLI11 app and returns the function that runs it. Errors are exceptions
// (lumen::ParameterError -> exit 2, any other -> exit 1), printed by main() as one line.
#ifndef lumenCli_h
#define lumenCli_h

#include "lumenProgress.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <string>

namespace lumen
{
namespace cli
{

struct Command
{
  CLI::App* App = nullptr;
  std::function<void()> Run;
};

Command AddPhantomCommand(CLI::App& parent);
Command AddInfoCommand(CLI::App& parent);
Command AddConvertCommand(CLI::App& parent);
Command AddRunCommand(CLI::App& parent);
Command AddSegmentCommand(CLI::App& parent);
Command AddSweepCommand(CLI::App& parent);
Command AddTextureCommand(CLI::App& parent);
Command AddSurfaceCommand(CLI::App& parent);
Command AddPathCommand(CLI::App& parent);
Command AddEvaluateCommand(CLI::App& parent);

/// Draws progress for a long step: a bar redrawn in place on a terminal, plain
/// "lumen: <label>: 40%" lines every 10 % otherwise (logs, CI). Silent with --quiet.
class ProgressPrinter
{
public:
  explicit ProgressPrinter(std::string label);
  ~ProgressPrinter();
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;

  /// A Progress whose reports reach this printer.
  lumen::Progress GetProgress();
  /// Ends the bar (prints 100 % and a newline on a terminal).
  void Finish();

private:
  void Print(double fraction, const std::string& stage);

  std::string Label;
  bool Terminal = false;
  bool Enabled = true;
  bool Finished = false;
  int LastDecile = -1;
  int LastPermille = -1;
  std::chrono::steady_clock::time_point Start;
};

/// Adds the example line that every subcommand's --help ends with.
void SetExample(CLI::App* app, const std::string& example);

} // namespace cli
} // namespace lumen

#endif
