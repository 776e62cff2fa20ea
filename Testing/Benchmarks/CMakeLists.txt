# Google Benchmark programs: each compares a Lumen stage with its peer in the same run.
# Build them with the rest and run them with `cmake --build build --target benchmarks`.
find_package(benchmark REQUIRED)
add_custom_target(benchmarks)

add_executable(BenchmarkTexture BenchmarkTexture.cxx)
target_link_libraries(BenchmarkTexture PRIVATE Lumen::Texture benchmark::benchmark)
lumen_set_warnings(BenchmarkTexture)
add_dependencies(benchmarks BenchmarkTexture)

add_executable(BenchmarkPhantom BenchmarkPhantom.cxx)
target_link_libraries(BenchmarkPhantom PRIVATE Lumen::Phantom benchmark::benchmark)
lumen_set_warnings(BenchmarkPhantom)
add_dependencies(benchmarks BenchmarkPhantom)
