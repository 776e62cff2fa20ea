# The `lumen` command line as a user runs it: exit codes, one-line errors, nothing written on
# failure. Each subcommand has its own test file.
# `lumen bench` is tested where the benchmark programs are built (not in the sanitizer build).
set(lumen_cli_bench_test)
if(LUMEN_BUILD_BENCHMARKS)
  set(lumen_cli_bench_test TestCliBench.cxx)
endif()
lumen_add_gtest(lumenCliTests
  SOURCES
    TestCliGeneral.cxx
    TestCliPath.cxx
    TestCliIO.cxx
    TestCliTexture.cxx
    TestCliSegment.cxx
    TestCliPhantom.cxx
    TestCliSweep.cxx
    TestCliCoverage.cxx
    TestCliHostile.cxx
    TestCliHostileMesh.cxx
    ${lumen_cli_bench_test}
  LIBRARIES Lumen::Core VTK::CommonDataModel VTK::IOXML)
add_dependencies(lumenCliTests lumen)

if(LUMEN_BUILD_BENCHMARKS)
  # CliBench runs BenchmarkTexture; Bench.SpeedGuard (below) BenchmarkTexture and BenchmarkPath.
  add_dependencies(lumenCliTests BenchmarkTexture BenchmarkPath)

  # The speed-regression guard: `lumen bench --quick --guard` on the guarded rows, ratios to a
  # peer measured in the same process (dual graph >= 3x VTK's edge neighbours, traced slice
  # centroids >= 50x vtkCutter), never absolute times.
  add_test(NAME Bench.SpeedGuard
    COMMAND lumen bench --quick --guard --filter "guard")
  set_tests_properties(Bench.SpeedGuard PROPERTIES LABELS unit TIMEOUT 600 RUN_SERIAL TRUE)

  # The viewer's fly-through against the same frames offscreen, block by block in one process
  # (about 3.5 minutes): the window's frame at most 1.25x the offscreen one (0.8x as a ratio),
  # which a loaded machine still meets (1.16x) and composing the views through Qt (1.54x) does
  # not. On a display of its own (lumen bench starts xvfb-run), the size the README's row has.
  add_dependencies(lumenCliTests BenchmarkViewer)
  add_test(NAME Bench.ViewerSpeedGuard
    COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY $<TARGET_FILE:lumen> bench --guard
      --filter "viewer fly-through.*guard")
  set_tests_properties(Bench.ViewerSpeedGuard PROPERTIES LABELS heavy TIMEOUT 900 RUN_SERIAL TRUE)
endif()

# `lumen run` whole and interrupted: its files are read back (IO) and its path checked against
# the phantom's analytic lumen (Phantom).
lumen_add_gtest(lumenCliRunTests
  SOURCES
    TestCliRun.cxx
    TestCliInterrupt.cxx
  LIBRARIES Lumen::Core Lumen::IO Lumen::Phantom)
add_dependencies(lumenCliRunTests lumen)

# `lumen render` and `lumen run`'s pictures open an offscreen window: one at a time on the shared
# X display, like the rendering tests.
lumen_add_gtest(lumenCliRenderTests
  SOURCES
    TestCliRender.cxx
  LIBRARIES Lumen::Core nlohmann_json::nlohmann_json
  LABELS rendering
  RESOURCE_LOCK display)
add_dependencies(lumenCliRenderTests lumen)
