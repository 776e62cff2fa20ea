# Lumen's VTK classes as VTK modules (vtk_module_scan / vtk_module_build), wrapped for the Python
# of Debian's VTK (python3-vtk9) as the package `lumen`. The stage libraries stay what they are
# (static Lumen::<Stage> targets the CLI, the tests and the viewer link); each VTK module here is a
# shared library that lists the vtkLumen* headers of its stage library for the wrappers and links
# that library, plus the VTK algorithms around the stages that are not VTK filters.
set(BUILD_SHARED_LIBS ON)

vtk_module_scan(
  MODULE_FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module
    ${CMAKE_CURRENT_SOURCE_DIR}/Rendering/vtk.module
  REQUEST_MODULES
    Lumen::vtkLumenFilters
    Lumen::vtkLumenRendering
  PROVIDES_MODULES lumen_vtk_modules
  HIDE_MODULES_FROM_CACHE ON)

vtk_module_build(
  MODULES ${lumen_vtk_modules}
  HEADERS_DESTINATION include/lumen
  LIBRARY_DESTINATION lib
  ARCHIVE_DESTINATION lib
  RUNTIME_DESTINATION bin
  HIERARCHY_DESTINATION lib/vtk/hierarchy/Lumen
  LICENSE_DESTINATION share/doc/lumen
  VERSION ${PROJECT_VERSION}
  SOVERSION 1)

add_subdirectory(Python)
