# Rendering tests open an OpenGL window offscreen: run them under `xvfb-run -a`. They share one X
# display, so they run one at a time (a second GL client connecting while another renders has
# been refused by Xvfb with "bad X server connection"), and their windows share one connection
# per process, opened with retries (Testing/Support/lumenOffscreenWindow.h).
find_package(X11 REQUIRED)
lumen_add_gtest(lumenRenderingTests
  SOURCES
    TestMucosaShader.cxx
    TestTextureImage.cxx
    TestScene.cxx
    TestTrackball.cxx
    TestChunkedActors.cxx
    TestCoverage.cxx
    TestUnfoldedView.cxx
    TestViewHelpers.cxx
    TestSliceView.cxx
    TestCameraMarker.cxx
    TestMovingView.cxx
    ${PROJECT_SOURCE_DIR}/Testing/Support/lumenOffscreenWindow.cxx
  LIBRARIES
    X11::X11
    Lumen::Rendering
    Lumen::Texture
    VTK::IOImage
    VTK::TestingRendering
    VTK::FiltersSources
    VTK::FiltersCore
    VTK::RenderingOpenGL2
  LABELS rendering
  RESOURCE_LOCK display)
vtk_module_autoinit(TARGETS lumenRenderingTests MODULES VTK::RenderingOpenGL2)
# The regression images live in the source tree (see TestTextureImage.cxx to regenerate them).
target_include_directories(lumenRenderingTests PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
target_compile_definitions(lumenRenderingTests
  PRIVATE LUMEN_BASELINE_DIR="${PROJECT_SOURCE_DIR}/Testing/Data/Baseline")

# The endoscope's collision, walk-through and keyframes, its readout and bookmarks: no window
# needed.
lumen_add_gtest(lumenEndoscopeTests
  SOURCES
    TestBookmarks.cxx
    TestCameraReadout.cxx
    TestCollision.cxx
    TestWalkThrough.cxx
  LIBRARIES
    Lumen::Rendering
    Lumen::Path
    VTK::CommonDataModel
    VTK::FiltersSources)
target_include_directories(lumenEndoscopeTests PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
# The endoscope style by injected events (a window, so with the other rendering tests).
target_sources(lumenRenderingTests PRIVATE TestEndoscopeStyle.cxx)
target_include_directories(lumenRenderingTests PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
# The interactor's default style comes from InteractionStyle (else a warning at each interactor;
# TestEndoscopeStyle.cxx registers the module).
target_link_libraries(lumenRenderingTests PRIVATE VTK::InteractionStyle)
