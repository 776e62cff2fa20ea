// Messages from the libraries to the user. Warnings are for results that are still usable (a
// front that touched the volume border, a skipped degenerate piece); errors are exceptions
// (lumenError.h), never log lines. The CLI prints to stderr; the viewer installs its own sink.
#ifndef lumenLog_h
#define lumenLog_h

#include <functional>
#include <string>

namespace lumen
{
namespace log
{

enum class Level
{
  Debug = 0,
  Info = 1,
  Warning = 2,
  Quiet = 3
};

using Sink = std::function<void(Level level, const std::string& message)>;

/// Messages below this level are dropped (default: Info).
void SetLevel(Level level);
Level GetLevel();

/// Replaces where messages go (default: stderr as "lumen: warning: ..." / "lumen: ...").
/// Passing an empty sink restores the default.
void SetSink(Sink sink);

void Debug(const std::string& message);
void Info(const std::string& message);
void Warning(const std::string& message);

} // namespace log
} // namespace lumen

#endif
