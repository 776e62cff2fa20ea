# Lumen::Path — the automated walk-through: slice centroids of the lumen surface, a
# least-squares B-spline through them that never leaves the lumen, and its evaluation.
lumen_add_module(Path
  SOURCES
    lumenBranchPath.cxx
    lumenBSpline.cxx
    lumenCentroids.cxx
    lumenClearance.cxx
    lumenPath.cxx
    lumenPathComponent.cxx
    lumenPathMesh.cxx
    lumenPathRefinement.cxx
    lumenRoute.cxx
    lumenSlicing.cxx
    vtkLumenBSplinePath.cxx
    vtkLumenSliceCentroids.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    VTK::CommonCore
    VTK::CommonDataModel
    VTK::CommonExecutionModel
  PRIVATE_DEPENDS
    # The edge neighbours (dual graph) the march traces each plane's contour through.
    Lumen::Mesh
    VTK::FiltersCore
    # The surface rasterised for the route's distance map.
    VTK::ImagingStencil)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
