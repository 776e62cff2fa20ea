# Lumen::Texture — flattening by rotation about shared edges (§4.2), lapped texture patches grown
# over the dual graph of Lumen::Mesh (§4.3, Algorithm 2), a stochastic mucosa texture generator,
# and the texture stage (lumenTextureStage.h) that the CLI, `lumen run` and the viewer share.
lumen_add_module(Texture
  SOURCES
    lumenLappedTexture.cxx
    lumenLappedTextureGrowth.cxx
    lumenLappedTextureOverlap.cxx
    lumenLappedTextureStatistics.cxx
    lumenMucosaTexture.cxx
    lumenSplotchLayers.cxx
    lumenTextureStage.cxx
    vtkLumenLappedTexture.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    Lumen::Mesh
    VTK::CommonDataModel
    VTK::CommonExecutionModel
  PRIVATE_DEPENDS
    VTK::FiltersCore)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
