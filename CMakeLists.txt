cmake_minimum_required(VERSION 3.20)
project(Lumen VERSION 0.1.0 DESCRIPTION "Interactive virtual endoscopy" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

option(LUMEN_BUILD_TESTING "Build Lumen's tests" ON)
option(LUMEN_BUILD_BENCHMARKS "Build Lumen's Google Benchmark programs" ON)
option(LUMEN_WRAP_PYTHON "Build Lumen's VTK classes as VTK modules wrapped for VTK's Python" ON)
option(LUMEN_USE_CCACHE "Compile through ccache when it is installed" ON)

if(LUMEN_USE_CCACHE)
  find_program(LUMEN_CCACHE ccache)
  if(LUMEN_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${LUMEN_CCACHE})
    set(CMAKE_C_COMPILER_LAUNCHER ${LUMEN_CCACHE})
  endif()
endif()

# Real data lives beside the repository (never inside it); tests skip when it is absent.
set(LUMEN_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data"
  CACHE PATH "Folder of real CT/MR data used by tests and benchmarks when present")
set(LUMEN_DATA_DIR "${PROJECT_SOURCE_DIR}/Data")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.0 REQUIRED)
# Qt before VTK: VTK's Qt widget (GUISupportQt, for the viewer) links Qt5::OpenGL.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL Test)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms
  FiltersCore FiltersGeneral FiltersGeometry FiltersModeling FiltersSources FiltersTexture
  FiltersExtraction FiltersHybrid
  ImagingCore ImagingGeneral ImagingMath ImagingStencil
  IOCore IOGeometry IOImage IOImport IOLegacy IOOggTheora IOPLY IOXML
  RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle
  TestingRendering GUISupportQt)
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIOGDCM ITKGDCM ITKIONRRD ITKIOMeta ITKIONIFTI ITKIOPNG
  ITKIOJPEG ITKIOBMP ITKIOTIFF ITKImageIntensity ITKImageGrid ITKVTK ITKImageStatistics)

include(CMake/LumenModule.cmake)

if(LUMEN_WRAP_PYTHON)
  if(NOT VTK_WRAP_PYTHON)
    message(FATAL_ERROR "LUMEN_WRAP_PYTHON needs VTK's Python wrapping (python3-vtk9); "
      "configure with -DLUMEN_WRAP_PYTHON=OFF to build without it")
  endif()
  # The Python that python3-vtk9 is built for, not whichever python3 comes first on PATH.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 with python3-vtk9")
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  # Where the package `lumen` is in the build tree: PYTHONPATH for `import lumen`.
  set(LUMEN_PYTHON_DESTINATION lib/python3/dist-packages)
  set(LUMEN_PYTHON_PATH ${PROJECT_BINARY_DIR}/${LUMEN_PYTHON_DESTINATION})
endif()

if(LUMEN_BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(Modules)
add_subdirectory(Applications)
if(LUMEN_WRAP_PYTHON)
  add_subdirectory(Wrapping)
endif()
if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
