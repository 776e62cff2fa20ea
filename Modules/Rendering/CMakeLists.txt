# Lumen::Rendering — what the renderer draws beyond plain VTK: the scene of a run and its views
# (lumenScene.h), offscreen windows on a shared X display, screenshots and video, the endoscope
# (collision, interactor style, walk-through with keyframes), the external trackball, surface
# coverage and the unfolded view, the solid procedural mucosa texture in the fragment shader.
# No Qt here.
find_package(X11 REQUIRED)
lumen_add_module(Rendering
  SOURCES
    lumenBookmarks.cxx
    lumenCameraMarker.cxx
    lumenCameraReadout.cxx
    lumenChunkedActors.cxx
    lumenCollision.cxx
    lumenCollisionInside.cxx
    lumenCoverage.cxx
    lumenCoveragePatches.cxx
    lumenCoverageStudy.cxx
    lumenLappedTextureActors.cxx
    lumenMucosaShader.cxx
    lumenRayCaster.cxx
    lumenRenderWindow.cxx
    lumenRunViews.cxx
    lumenScene.cxx
    lumenSceneExport.cxx
    lumenSliceView.cxx
    lumenUnfoldedDisplay.cxx
    lumenUnfoldedView.cxx
    lumenWalkThrough.cxx
    lumenWallLocator.cxx
    vtkLumenEndoscopeStyle.cxx
    vtkLumenPathCuller.cxx
    vtkLumenReducedResolutionPass.cxx
    vtkLumenSliceOutline.cxx
    vtkLumenTrackballStyle.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    Lumen::Path
    Lumen::Pipeline
    VTK::RenderingCore
    VTK::InteractionStyle
    VTK::CommonDataModel
  PRIVATE_DEPENDS
    VTK::FiltersCore
    VTK::FiltersGeneral
    VTK::FiltersModeling
    VTK::ImagingCore
    VTK::IOOggTheora
    VTK::RenderingOpenGL2
    X11::X11)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
