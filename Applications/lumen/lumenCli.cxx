#include "lumenCli.h"

#include "lumenLog.h"

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include <unistd.h>

namespace lumen
{
namespace cli
{

namespace
{
/// Per subcommand: parameter key -> the flag that sets it.
std::map<const CLI::App*, std::map<std::string, CLI::Option*>>& FlagRegistry()
{
  static std::map<const CLI::App*, std::map<std::string, CLI::Option*>> registry;
  return registry;
}
} // namespace

void RecordFlag(CLI::App* app, const std::string& key, CLI::Option* flag)
{
  FlagRegistry()[app][key] = flag;
}

std::string DescribeParameterError(CLI::App* app, const ParameterError& error)
{
  const auto& registry = FlagRegistry();
  const auto flags = registry.find(app);
  if (error.GetParameter().empty() || flags == registry.end())
  {
    return error.what();
  }
  const auto flag = flags->second.find(error.GetParameter());
  if (flag == flags->second.end() || flag->second->count() == 0)
  {
    return error.what();
  }
  // The longest name the user may have typed: "--spacing" rather than "-s".
  std::string name = flag->second->get_name();
  const auto& longNames = flag->second->get_lnames();
  if (!longNames.empty())
  {
    name = "--" + longNames.front();
  }
  return name + ": " + error.GetReason();
}

ProgressPrinter::ProgressPrinter(std::string label, std::shared_ptr<std::atomic<bool>> cancel)
  : Label(std::move(label))
  , Cancel(std::move(cancel))
  , Terminal(::isatty(STDERR_FILENO) != 0)
  , Enabled(lumen::log::GetLevel() <= lumen::log::Level::Info)
  , Start(std::chrono::steady_clock::now())
{
}

ProgressPrinter::~ProgressPrinter()
{
  if (this->Terminal && this->Enabled && this->LastPermille >= 0 && !this->Finished)
  {
    std::cerr << std::endl;
  }
}

lumen::Progress ProgressPrinter::GetProgress()
{
  return lumen::Progress([this](double fraction, const std::string& stage)
    { this->Print(fraction, stage); },
    this->Cancel);
}

void ProgressPrinter::Print(double fraction, const std::string& stage)
{
  if (!this->Enabled)
  {
    return;
  }
  const std::string what = stage.empty() ? this->Label : this->Label + " (" + stage + ")";
  if (this->Terminal)
  {
    const int permille = static_cast<int>(fraction * 1000.0);
    if (permille == this->LastPermille)
    {
      return;
    }
    this->LastPermille = permille;
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::cerr << "\r" << what << " [" << std::string(filled, '#')
              << std::string(width - filled, ' ') << "] " << std::setw(3)
              << static_cast<int>(fraction * 100.0) << "%\033[K" << std::flush;
    return;
  }
  const int decile = static_cast<int>(fraction * 10.0);
  if (decile != this->LastDecile)
  {
    this->LastDecile = decile;
    std::cerr << "lumen: " << what << ": " << decile * 10 << "%" << std::endl;
  }
}

void ProgressPrinter::Finish()
{
  if (this->Finished)
  {
    return;
  }
  this->Print(1.0, {});
  this->Finished = true;
  if (this->Terminal && this->Enabled)
  {
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - this->Start).count();
    std::cerr << " " << std::fixed << std::setprecision(1) << seconds << " s" << std::endl;
  }
}

void SetExample(CLI::App* app, const std::string& example)
{
  app->footer("Example:\n  " + example);
}

} // namespace cli
} // namespace lumen
