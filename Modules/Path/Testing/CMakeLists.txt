lumen_add_gtest(lumenPathTests
  SOURCES
    TestBSpline.cxx
    TestSliceCentroids.cxx
    TestBSplinePath.cxx
    TestPathDigest.cxx
    TestPathRefinement.cxx
    TestPathRealData.cxx
  LIBRARIES Lumen::Path Lumen::IO VTK::FiltersCore VTK::FiltersSources)

lumen_add_gtest(lumenPathPhantomTests
  SOURCES
    TestPathPhantom.cxx
  LIBRARIES Lumen::Path Lumen::Phantom Lumen::Surface)

lumen_add_gtest(lumenPathPhantomHeavyTests
  SOURCES
    TestPathPhantomHeavy.cxx
  LIBRARIES Lumen::Path Lumen::Phantom Lumen::Surface
  LABELS heavy)
