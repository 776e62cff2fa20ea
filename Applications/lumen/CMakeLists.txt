add_executable(lumen
  lumen.cxx
  lumenCli.cxx
  lumenCommandConvert.cxx
  lumenCommandInfo.cxx
  lumenCommandPhantom.cxx
  lumenCommandSegment.cxx
  lumenCommandSweep.cxx
  lumenCommandTexture.cxx
  lumenCommandRun.cxx
  lumenCommandSurface.cxx
  lumenCommandPath.cxx
  lumenCommandEvaluate.cxx
  lumenCommandRender.cxx
  lumenCommandCoverage.cxx
  lumenCommandBench.cxx
  lumenInterrupt.cxx
  lumenSegmentationFlags.cxx)
target_link_libraries(lumen PRIVATE Lumen::Core Lumen::IO Lumen::Phantom CLI11::CLI11)
target_link_libraries(lumen PRIVATE Lumen::Texture VTK::IOImage)
target_link_libraries(lumen PRIVATE Lumen::Mesh Lumen::Surface Lumen::Path)
target_link_libraries(lumen PRIVATE Lumen::Segmentation Lumen::Pipeline Lumen::Rendering)
vtk_module_autoinit(TARGETS lumen MODULES VTK::RenderingOpenGL2)
target_compile_definitions(lumen PRIVATE LUMEN_VERSION="${PROJECT_VERSION}")
lumen_set_warnings(lumen)
