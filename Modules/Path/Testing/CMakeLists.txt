lumen_add_gtest(lumenPathTests
  SOURCES
    TestBSpline.cxx
    TestSliceCentroids.cxx
    TestBSplinePath.cxx
    TestPathRealData.cxx
  LIBRARIES Lumen::Path Lumen::IO VTK::FiltersCore VTK::FiltersSources)
