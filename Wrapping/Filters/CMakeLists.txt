# Lumen::vtkLumenFilters — the VTK filters of Lumen::Path and Lumen::Texture (their headers are
# listed for the wrappers, their code comes from the stage libraries) and VTK algorithms around
# the stages that are not VTK filters: the phantom, the segmentation, the surface, the whole run,
# the evaluation against the phantom's ground truth, and the dual graph of Lumen::Mesh.
set(classes
  vtkLumenDualGraph
  vtkLumenEvaluation
  vtkLumenPhantomSource
  vtkLumenRun
  vtkLumenSegmentation
  vtkLumenSurface)

vtk_module_add_module(Lumen::vtkLumenFilters
  CLASSES ${classes}
  HEADERS
    ${PROJECT_SOURCE_DIR}/Modules/Path/vtkLumenSliceCentroids.h
    ${PROJECT_SOURCE_DIR}/Modules/Path/vtkLumenBSplinePath.h
    ${PROJECT_SOURCE_DIR}/Modules/Texture/vtkLumenLappedTexture.h
  PRIVATE_HEADERS
    vtkLumenStageSupport.h
  SOURCES
    vtkLumenStageSupport.cxx)
vtk_module_link(Lumen::vtkLumenFilters
  PUBLIC
    Lumen::Path
    Lumen::Texture
  PRIVATE
    Lumen::Mesh
    Lumen::Pipeline)
lumen_set_warnings(vtkLumenFilters)
