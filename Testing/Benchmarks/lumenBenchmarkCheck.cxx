#include "lumenBenchmarkCheck.h"

#include <atomic>
#include <iostream>
#include <sstream>

namespace lumen
{
namespace bench
{
namespace
{
std::atomic<bool> Failed{ false };

} // namespace

bool Require(benchmark::State& state, bool condition, const std::string& what)
{
  if (!condition)
  {
    Failed = true;
    std::cerr << "benchmark check failed: " << what << std::endl;
    state.SkipWithError(what.c_str());
  }
  return condition;
}

bool RequireEqualCounts(benchmark::State& state, double a, double b, const std::string& what)
{
  std::ostringstream message;
  message << what << ": " << a << " != " << b;
  return Require(state, a == b, message.str());
}

bool AnyCheckFailed()
{
  return Failed;
}

int Main(int argc, char** argv)
{
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
  {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return Failed ? 1 : 0;
}

} // namespace bench
} // namespace lumen
