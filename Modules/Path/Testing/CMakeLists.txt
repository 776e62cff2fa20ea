lumen_add_gtest(lumenPathTests
  SOURCES
    TestBSpline.cxx
    TestBranchPath.cxx
    TestSliceCentroids.cxx
    TestBSplinePath.cxx
    TestPathDigest.cxx
    TestPathRefinement.cxx
    TestPathRealData.cxx
    TestPathComponent.cxx
  LIBRARIES Lumen::Path Lumen::IO VTK::FiltersCore VTK::FiltersSources)

lumen_add_gtest(lumenPathPhantomTests
  SOURCES
    TestPathPhantom.cxx
  LIBRARIES Lumen::Path Lumen::Phantom Lumen::Surface)

# Cancel latency and progress gaps on a 4M-triangle tube (about 15 s): timed, so heavy and alone on
# the machine (RUN_SERIAL). The abort's logic is tested in lumenPathTests without timing.
lumen_add_gtest(lumenPathCancelTests
  SOURCES
    TestPathCancel.cxx
  LIBRARIES Lumen::Path
  LABELS heavy
  RUN_SERIAL)

lumen_add_gtest(lumenPathPhantomHeavyTests
  SOURCES
    TestPathPhantomHeavy.cxx
  LIBRARIES Lumen::Path Lumen::Phantom Lumen::Surface
  LABELS heavy)

# Branch-aware paths on the shared airway tree and VMTK's aorta (about a minute in all).
lumen_add_gtest(lumenBranchPathRealDataTests
  SOURCES
    TestBranchPathRealData.cxx
  LIBRARIES Lumen::Path Lumen::IO Lumen::Surface
  LABELS heavy)
