# Lumen::Rendering — what the renderer draws beyond plain VTK: the solid procedural mucosa
# texture in the fragment shader (no texture coordinates needed). No Qt here.
lumen_add_module(Rendering
  SOURCES
    lumenLappedTextureActors.cxx
    lumenMucosaShader.cxx
    lumenCoverage.cxx
    lumenCoveragePatches.cxx
    lumenRayCaster.cxx
    lumenCoverageStudy.cxx
    lumenUnfoldedView.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    VTK::RenderingCore
    VTK::CommonDataModel
  PRIVATE_DEPENDS
    VTK::FiltersModeling
    VTK::RenderingOpenGL2)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
