# The Python package `lumen`: one extension module per VTK module (lumen.vtkLumenFilters,
# lumen.vtkLumenRendering) and lumen/__init__.py, which imports both. In the build tree it is
# ${LUMEN_PYTHON_PATH}/lumen, so PYTHONPATH=${LUMEN_PYTHON_PATH} is all
# `import lumen` needs (the extensions find their libraries through their RPATH).
vtk_module_wrap_python(
  MODULES ${lumen_vtk_modules}
  TARGET Lumen::vtkLumenPythonModules
  PYTHON_PACKAGE lumen
  MODULE_DESTINATION ${LUMEN_PYTHON_DESTINATION}
  LIBRARY_DESTINATION lib
  INSTALL_HEADERS OFF
  BUILD_STATIC OFF)

configure_file(lumen/__init__.py
  ${PROJECT_BINARY_DIR}/${LUMEN_PYTHON_DESTINATION}/lumen/__init__.py COPYONLY)
