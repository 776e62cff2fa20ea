# Lumen::Texture — the dual graph of a mesh (the report's Algorithm 1, faithful and fast),
# flattening by rotation about shared edges (§4.2), lapped texture patches (§4.3, Algorithm 2) and
# a stochastic mucosa texture generator.
lumen_add_module(Texture
  SOURCES
    lumenDualGraph.cxx
    lumenLappedTexture.cxx
    lumenMucosaTexture.cxx
    vtkLumenLappedTexture.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    VTK::CommonDataModel
    VTK::CommonExecutionModel
  PRIVATE_DEPENDS
    VTK::FiltersCore)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
