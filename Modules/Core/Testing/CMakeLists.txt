lumen_add_gtest(lumenCoreTests
  SOURCES
    TestOutput.cxx
    TestParse.cxx
    TestJson.cxx
    TestProgress.cxx
    TestGeometry.cxx
    TestMemory.cxx
  LIBRARIES Lumen::Core)
