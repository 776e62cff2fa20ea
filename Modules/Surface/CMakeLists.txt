# Lumen::Surface — the lumen surface from a mask or a level set, in the volume's physical frame,
# with smoothing, normals, a decimated model-view copy and a quality report.
lumen_add_module(Surface
  SOURCES
    lumenSurface.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    VTK::CommonCore
    VTK::CommonDataModel
  PRIVATE_DEPENDS
    VTK::CommonExecutionModel
    VTK::FiltersCore
    VTK::ImagingCore)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
