# Lumen from Python: pytest files run by ctest (one ctest case per file) against the package in
# the build tree, with the one variable a user sets (PYTHONPATH) and the `lumen` command as the
# reference the Python pipeline must reproduce.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
  RESULT_VARIABLE lumen_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(lumen_pytest_missing)
  message(FATAL_ERROR "Lumen's Python tests need pytest for ${Python3_EXECUTABLE} "
    "(Debian: python3-pytest; CMake/install-dependencies.sh installs it)")
endif()

foreach(name pipeline phantom_source reference_counting walk_regression)
  add_test(NAME Python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES
    LABELS python
    TIMEOUT 300
    ENVIRONMENT
      "PYTHONPATH=${LUMEN_PYTHON_PATH};LUMEN_EXECUTABLE=$<TARGET_FILE:lumen>;LUMEN_TEST_BASELINE_DIR=${PROJECT_SOURCE_DIR}/Testing/Data/Baseline")
endforeach()
