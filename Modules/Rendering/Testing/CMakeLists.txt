# Rendering tests open an OpenGL window offscreen: run them under `xvfb-run -a`.
lumen_add_gtest(lumenRenderingTests
  SOURCES
    TestMucosaShader.cxx
  LIBRARIES
    Lumen::Rendering
    VTK::FiltersSources
    VTK::RenderingOpenGL2
  LABELS rendering)
vtk_module_autoinit(TARGETS lumenRenderingTests MODULES VTK::RenderingOpenGL2)
