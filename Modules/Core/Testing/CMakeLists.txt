lumen_add_gtest(lumenCoreTests
  SOURCES
    TestOutput.cxx
    TestParse.cxx
    TestProgress.cxx
    TestGeometry.cxx
    TestMemory.cxx
  LIBRARIES Lumen::Core)
