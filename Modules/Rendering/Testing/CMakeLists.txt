# Rendering tests open an OpenGL window offscreen: run them under `xvfb-run -a`. They share one X
# display, so they run one at a time (a second GL client connecting while another renders has
# been refused by Xvfb with "bad X server connection"), and their windows share one connection
# per process, opened with retries (Testing/Support/lumenOffscreenWindow.h).
find_package(X11 REQUIRED)
lumen_add_gtest(lumenRenderingTests
  SOURCES
    TestMucosaShader.cxx
    TestTextureImage.cxx
    TestCoverage.cxx
    TestUnfoldedView.cxx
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
target_compile_definitions(lumenRenderingTests
  PRIVATE LUMEN_BASELINE_DIR="${PROJECT_SOURCE_DIR}/Testing/Data/Baseline")
