# Lumen::vtkLumenRendering — the interactor styles of Lumen::Rendering (the endoscope and the
# external trackball; their headers are listed for the wrappers, their code comes from the stage
# library), the walk-through camera, the coverage study and the unfolded view.
vtk_module_add_module(Lumen::vtkLumenRendering
  CLASSES
    vtkLumenCoverage
    vtkLumenUnfoldedView
    vtkLumenWalkThroughCamera
  HEADERS
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/vtkLumenEndoscopeStyle.h
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/vtkLumenTrackballStyle.h)
vtk_module_link(Lumen::vtkLumenRendering PUBLIC Lumen::Rendering)
lumen_set_warnings(vtkLumenRendering)
