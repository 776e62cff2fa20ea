lumen_add_gtest(lumenMeshTests
  SOURCES
    TestDualGraph.cxx
    ${PROJECT_SOURCE_DIR}/Testing/Support/lumenDualGraphPeers.cxx
  LIBRARIES
    Lumen::Mesh
    VTK::FiltersSources
    VTK::FiltersCore)
