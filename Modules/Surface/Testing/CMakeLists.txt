lumen_add_gtest(lumenSurfaceTests
  SOURCES
    TestSurface.cxx
  LIBRARIES Lumen::Surface Lumen::Path VTK::FiltersCore)
