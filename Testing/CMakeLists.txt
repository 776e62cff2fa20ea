# Tests that span stages: the `lumen` command line. Each module's own tests live in
# Modules/<Stage>/Testing. Benchmarks are Google Benchmark programs, not ctest cases.
add_subdirectory(CLI)
if(LUMEN_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()
