// Ctrl-C and SIGTERM during a long command (`lumen run`): the signal handler only sets atomic
// flags; the cancel flag travels in the run's Progress, so the running stage stops at its next
// cancel point, its staging folder is removed as the stack unwinds, and the files of the stages
// that completed stay as they were. main() prints one line and exits with 128 + the signal
// (130 for SIGINT, 143 for SIGTERM), the shells' convention.
#ifndef lumenInterrupt_h
#define lumenInterrupt_h

#include <atomic>
#include <csignal>
#include <memory>
#include <stdexcept>
#include <string>

namespace lumen
{
namespace cli
{

/// Thrown when a run stopped because of a signal; main() prints what() as one line.
class Interrupted : public std::runtime_error
{
public:
  Interrupted(int signal, const std::string& message)
    : std::runtime_error(message)
    , Signal(signal)
  {
  }
  int GetSignal() const { return this->Signal; }
  /// 128 + the signal number.
  int GetExitCode() const { return 128 + this->Signal; }

private:
  int Signal;
};

/// Handles SIGINT and SIGTERM while it lives (a signal the process was started with ignored
/// stays ignored) and restores the previous handlers after. One per process at a time. A second
/// signal of the same kind gets the default action (the handler is reset when it runs), so a
/// user can still kill a run that does not reach a cancel point.
class InterruptGuard
{
public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// The flag the handler sets; give it to every Progress of the run.
  std::shared_ptr<std::atomic<bool>> GetCancelFlag() const;
  /// The signal received so far (0: none).
  static int Received();
  /// Throws Interrupted with "<what>" in its message when a signal was received.
  static void Check(const std::string& what);
  /// The Interrupted for the signal received, "lumen: interrupted by SIGINT <what>".
  static Interrupted Make(const std::string& what);

private:
  struct sigaction PreviousInt;
  struct sigaction PreviousTerm;
  bool InstalledInt = false;
  bool InstalledTerm = false;
};

} // namespace cli
} // namespace lumen

#endif
