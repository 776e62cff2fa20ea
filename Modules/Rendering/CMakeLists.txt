# Lumen::Rendering — what the renderer draws beyond plain VTK: the scene of a run and its views
# (lumenScene.h), offscreen windows on a shared X display, the solid procedural mucosa texture in
# the fragment shader (no texture coordinates needed). No Qt here.
find_package(X11 REQUIRED)
lumen_add_module(Rendering
  SOURCES
    lumenChunkedActors.cxx
    lumenLappedTextureActors.cxx
    lumenMucosaShader.cxx
    lumenRenderWindow.cxx
    lumenRunViews.cxx
    lumenScene.cxx
    lumenSceneExport.cxx
    vtkLumenTrackballStyle.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    Lumen::Path
    Lumen::Pipeline
    VTK::RenderingCore
    VTK::InteractionStyle
  PRIVATE_DEPENDS
    VTK::FiltersCore
    VTK::FiltersGeneral
    VTK::ImagingCore
    VTK::IOOggTheora
    VTK::RenderingOpenGL2
    X11::X11)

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
