# Google Benchmark programs: each compares a Lumen stage with its peer in the same run.
# Build them with the rest and run them with `cmake --build build --target benchmarks`.
find_package(benchmark REQUIRED)
add_custom_target(benchmarks)
