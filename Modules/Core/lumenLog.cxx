#include "lumenLog.h"

#include <atomic>
#include <iostream>
#include <mutex>

namespace lumen
{
namespace log
{
namespace
{
std::atomic<Level> CurrentLevel{ Level::Info };
std::mutex SinkMutex;
Sink CurrentSink;

void Emit(Level level, const std::string& message)
{
  if (level < CurrentLevel.load())
  {
    return;
  }
  std::lock_guard<std::mutex> lock(SinkMutex);
  if (CurrentSink)
  {
    CurrentSink(level, message);
    return;
  }
  switch (level)
  {
    case Level::Warning:
      std::cerr << "lumen: warning: " << message << std::endl;
      break;
    case Level::Debug:
      std::cerr << "lumen: debug: " << message << std::endl;
      break;
    default:
      std::cerr << "lumen: " << message << std::endl;
      break;
  }
}
} // namespace

void SetLevel(Level level)
{
  CurrentLevel.store(level);
}

Level GetLevel()
{
  return CurrentLevel.load();
}

void SetSink(Sink sink)
{
  std::lock_guard<std::mutex> lock(SinkMutex);
  CurrentSink = std::move(sink);
}

void Debug(const std::string& message)
{
  Emit(Level::Debug, message);
}

void Info(const std::string& message)
{
  Emit(Level::Info, message);
}

void Warning(const std::string& message)
{
  Emit(Level::Warning, message);
}

} // namespace log
} // namespace lumen
