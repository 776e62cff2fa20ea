# Lumen::Rendering — what the renderer draws beyond plain VTK: the solid procedural mucosa
# texture in the fragment shader (no texture coordinates needed). No Qt here.
lumen_add_module(Rendering
  SOURCES
    lumenLappedTextureActors.cxx
    lumenMucosaShader.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    VTK::RenderingCore
  PRIVATE_DEPENDS
    VTK::RenderingOpenGL2)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()

# The endoscope: wall collision, the free-flight interactor style and the walk-through.
target_sources(lumenRendering PRIVATE
  lumenCollision.cxx
  lumenWalkThrough.cxx
  lumenWallLocator.cxx
  vtkLumenEndoscopeStyle.cxx)
target_link_libraries(lumenRendering
  PUBLIC VTK::CommonDataModel VTK::RenderingCore
  PRIVATE VTK::CommonCore VTK::FiltersCore)
