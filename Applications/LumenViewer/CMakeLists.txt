# lumen-viewer: the Qt window a trainee flies in. It binds widgets to the stages' parameter
# structs and calls the pipeline and rendering libraries (Modules/Pipeline, Modules/Rendering);
# the algorithms and the drawing live there, not here. The window's classes are a library so the
# QTest suite drives the same window the binary shows.
add_library(lumenViewer STATIC
  lumenViewerDocument.cxx
  lumenViewerRunner.cxx
  lumenViewerPanel.cxx
  lumenViewerView3D.cxx
  lumenViewerBudget.h
  lumenViewerSlices.cxx
  lumenViewerMiniMap.cxx
  lumenViewerBookmarks.cxx
  lumenViewerWindow.cxx
  lumenViewerWindowActions.cxx)
set_target_properties(lumenViewer PROPERTIES AUTOMOC ON)
target_include_directories(lumenViewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lumenViewer
  PUBLIC Qt5::Widgets VTK::GUISupportQt Lumen::Pipeline Lumen::Rendering
  PRIVATE Lumen::IO Lumen::Mesh VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::IOImage VTK::FiltersSources
    VTK::FiltersCore VTK::FiltersTexture)
lumen_set_warnings(lumenViewer)

add_executable(lumen-viewer lumenViewerMain.cxx)
target_link_libraries(lumen-viewer PRIVATE lumenViewer)
vtk_module_autoinit(TARGETS lumen-viewer MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle
  VTK::GUISupportQt)
lumen_set_warnings(lumen-viewer)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
target_compile_definitions(lumen-viewer PRIVATE LUMEN_VERSION="${PROJECT_VERSION}")
