lumen_add_gtest(lumenPathTests
  SOURCES
    TestBSpline.cxx
    TestSliceCentroids.cxx
    TestBSplinePath.cxx
  LIBRARIES Lumen::Path VTK::FiltersCore VTK::FiltersSources)
