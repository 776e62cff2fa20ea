# The `lumen` command line as a user runs it: exit codes, one-line errors, nothing written on
# failure. Each subcommand has its own test file.
lumen_add_gtest(lumenCliTests
  SOURCES
    TestCliGeneral.cxx
    TestCliPath.cxx
    TestCliIO.cxx
    TestCliTexture.cxx
    TestCliRun.cxx
    TestCliSegment.cxx
    TestCliPhantom.cxx
    TestCliSweep.cxx
    TestCliCoverage.cxx
  LIBRARIES Lumen::Core)
add_dependencies(lumenCliTests lumen)
