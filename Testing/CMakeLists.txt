# Tests that span stages: the `lumen` command line and Lumen from Python. Each module's own tests
# live in Modules/<Stage>/Testing. Benchmarks are Google Benchmark programs, not ctest cases.
add_subdirectory(CLI)
if(LUMEN_WRAP_PYTHON)
  add_subdirectory(Python)
endif()
if(LUMEN_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()
