// Linked into every benchmark program: each benchmark checks that Lumen's result equals its
// peer's (counts, Dice, centroid distance) and a mismatch fails loudly, as a benchmark error
// (state.SkipWithError, "error_occurred" in the JSON output) and a non-zero exit of the program,
// so a speed-up that changes the answer cannot pass as one.
#ifndef lumenBenchmarkCheck_h
#define lumenBenchmarkCheck_h

#include <benchmark/benchmark.h>

#include <string>

namespace lumen
{
namespace bench
{

/// When `condition` is false: the benchmark ends with `what` as its error (printed to stderr as
/// well) and the program will exit with 1. Returns `condition`.
bool Require(benchmark::State& state, bool condition, const std::string& what);

/// Require(a == b) with both counts in the message.
bool RequireEqualCounts(benchmark::State& state, double a, double b, const std::string& what);

/// True once a Require failed in this process.
bool AnyCheckFailed();

/// The programs' main: runs the benchmarks chosen on the command line; exit code 1 when a check
/// failed. Every benchmark error (a missing input as well) goes through Require.
int Main(int argc, char** argv);

} // namespace bench
} // namespace lumen

#define LUMEN_BENCHMARK_MAIN()                                                                     \
  int main(int argc, char** argv)                                                                  \
  {                                                                                                \
    return lumen::bench::Main(argc, argv);                                                         \
  }

#endif
