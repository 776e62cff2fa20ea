#include "lumenInterrupt.h"

#include <cstring>

namespace lumen
{
namespace cli
{
namespace
{
std::atomic<bool> CancelRequested{ false };
std::atomic<int> SignalReceived{ 0 };
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
  "the signal handler may only touch lock-free atomics");

extern "C" void OnSignal(int signal)
{
  SignalReceived.store(signal);
  CancelRequested.store(true);
}

bool Install(int signal, struct sigaction& previous)
{
  if (::sigaction(signal, nullptr, &previous) != 0 || previous.sa_handler == SIG_IGN)
  {
    return false; // started with the signal ignored (nohup, a background job): keep it so
  }
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: a second signal gets the default action. SA_RESTART: a write under way
  // goes on (the stage's files are whole), the run stops at its next cancel point.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  return ::sigaction(signal, &action, nullptr) == 0;
}

const char* SignalName(int signal)
{
  switch (signal)
  {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}
} // namespace

InterruptGuard::InterruptGuard()
{
  CancelRequested.store(false);
  SignalReceived.store(0);
  this->InstalledInt = Install(SIGINT, this->PreviousInt);
  this->InstalledTerm = Install(SIGTERM, this->PreviousTerm);
}

InterruptGuard::~InterruptGuard()
{
  if (this->InstalledInt)
  {
    ::sigaction(SIGINT, &this->PreviousInt, nullptr);
  }
  if (this->InstalledTerm)
  {
    ::sigaction(SIGTERM, &this->PreviousTerm, nullptr);
  }
}

std::shared_ptr<std::atomic<bool>> InterruptGuard::GetCancelFlag() const
{
  // The flag is a static the handler can reach; the pointer does not own it.
  return std::shared_ptr<std::atomic<bool>>(&CancelRequested, [](std::atomic<bool>*) {});
}

int InterruptGuard::Received()
{
  return SignalReceived.load();
}

void InterruptGuard::Check(const std::string& what)
{
  if (Received() != 0)
  {
    throw Make(what);
  }
}

Interrupted InterruptGuard::Make(const std::string& what)
{
  const int signal = Received();
  return Interrupted(signal, std::string("interrupted by ") + SignalName(signal) + " " + what);
}

} // namespace cli
} // namespace lumen
