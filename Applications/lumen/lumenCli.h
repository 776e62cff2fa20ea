// The `lumen` command line: each subcommand lives in its own lumenCommand<Name>.cxx, adds its
// options to the CLI11 app and returns the function that runs it. Errors are exceptions
// (lumen::ParameterError -> exit 2, any other -> exit 1), printed by main() as one line.
#ifndef lumenCli_h
#define lumenCli_h

#include "lumenError.h"
#include "lumenProgress.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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
Command AddRenderCommand(CLI::App& parent);
Command AddCoverageCommand(CLI::App& parent);
Command AddBenchCommand(CLI::App& parent);

/// Draws progress for a long step: a bar redrawn in place on a terminal, plain
/// "lumen: <label>: 40%" lines every 10 % otherwise (logs, CI). Silent with --quiet.
class ProgressPrinter
{
public:
  /// `cancel`: the flag a Ctrl-C sets (InterruptGuard), carried by every Progress it hands out.
  explicit ProgressPrinter(std::string label, std::shared_ptr<std::atomic<bool>> cancel = nullptr);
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
  std::shared_ptr<std::atomic<bool>> Cancel;
  bool Terminal = false;
  bool Enabled = true;
  bool Finished = false;
  int LastDecile = -1;
  int LastPermille = -1;
  std::chrono::steady_clock::time_point Start;
};

/// Adds the example line that every subcommand's --help ends with.
void SetExample(CLI::App* app, const std::string& example);

/// Records that `flag` of `app` sets the parameter `key` (its JSON key, as library errors name
/// it), so that an error about the parameter is printed with the flag when the user gave it.
void RecordFlag(CLI::App* app, const std::string& key, CLI::Option* flag);

/// The message of `error` as the user of `app` should read it: "<flag>: <reason>" when the
/// parameter it names was set by a flag that was given, else the message as it is (the value
/// came from a --config file or a default, which the key names).
std::string DescribeParameterError(CLI::App* app, const ParameterError& error);

/// Flags bound to the members of a stage's parameter struct P. Each flag's default in --help is
/// the struct's own default; Apply sets on a struct (read from --config or default) only the
/// flags the user gave, so flags override the file and nothing is copied field by field; each
/// flag is recorded with the member's JSON key (RecordFlag), prefixed with `section` and a dot
/// when the struct is a section of run.json.
template <class P>
class ParameterFlags
{
public:
  explicit ParameterFlags(CLI::App* app, std::string section = {})
    : App(app)
    , Section(std::move(section))
  {
  }

  template <class T>
  CLI::Option* Add(
    const std::string& flag, T P::*member, const std::string& key, const std::string& help)
  {
    auto value = std::make_shared<T>(P().*member);
    CLI::Option* option = this->App->add_option(flag, *value, help)->capture_default_str();
    this->Setters.push_back(
      [option, value, member](P& p)
      {
        if (option->count() > 0)
        {
          p.*member = *value;
        }
      });
    RecordFlag(this->App, this->Key(key), option);
    return option;
  }

  /// A flag without a value that sets a bool member to `value`.
  CLI::Option* AddSwitch(const std::string& flag, bool P::*member, bool value,
    const std::string& key, const std::string& help)
  {
    CLI::Option* option = this->App->add_flag(flag, help);
    this->Setters.push_back(
      [option, member, value](P& p)
      {
        if (option->count() > 0)
        {
          p.*member = value;
        }
      });
    RecordFlag(this->App, this->Key(key), option);
    return option;
  }

  void Apply(P& parameters) const
  {
    for (const auto& set : this->Setters)
    {
      set(parameters);
    }
  }

private:
  std::string Key(const std::string& key) const
  {
    return this->Section.empty() ? key : this->Section + "." + key;
  }

  CLI::App* App;
  std::string Section;
  std::vector<std::function<void(P&)>> Setters;
};

} // namespace cli
} // namespace lumen

#endif
