# Lumen::Texture — the dual graph of a mesh (the report's Algorithm 1, faithful and fast),
# flattening by rotation about shared edges (§4.2), lapped texture patches (§4.3, Algorithm 2) and
# a stochastic mucosa texture generator, and the texture stage (lumenTextureStage.h) that the CLI,
# `lumen run` and the viewer share.
lumen_add_module(Texture
  SOURCES
    lumenDualGraph.cxx
    lumenLappedTexture.cxx
    lumenMucosaTexture.cxx
    lumenTextureStage.cxx
    vtkLumenLappedTexture.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    VTK::CommonDataModel
    VTK::CommonExecutionModel
  PRIVATE_DEPENDS
    VTK::FiltersCore)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
