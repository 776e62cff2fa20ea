# Google Benchmark programs: each compares a Lumen stage with its peer in the same run.
# Build them with the rest and run them with `cmake --build build --target benchmarks`.
find_package(benchmark REQUIRED)
# meshopt_generateAdjacencyIndexBuffer, the third peer of the dual graph (libmeshoptimizer-dev).
find_package(meshoptimizer REQUIRED)
add_custom_target(benchmarks)
# Every program links lumenBenchmarkMemory.cxx (freed memory kept for reuse, as the lumen command
# does) and lumenBenchmarkCheck.cxx (a result that differs from the peer's fails the program).

add_executable(BenchmarkTexture BenchmarkTexture.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx
  ${PROJECT_SOURCE_DIR}/Testing/Support/lumenDualGraphPeers.cxx)
target_link_libraries(BenchmarkTexture PRIVATE Lumen::Texture meshoptimizer::meshoptimizer
  benchmark::benchmark)
target_include_directories(BenchmarkTexture PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
lumen_set_warnings(BenchmarkTexture)
add_dependencies(benchmarks BenchmarkTexture)

# Frame times of the shader and lapped textures: run under `xvfb-run -a`.
find_package(X11 REQUIRED)
add_executable(BenchmarkTextureRendering BenchmarkTextureRendering.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx
  ${PROJECT_SOURCE_DIR}/Testing/Support/lumenOffscreenWindow.cxx)
target_link_libraries(BenchmarkTextureRendering PRIVATE Lumen::Rendering Lumen::Texture VTK::FiltersCore VTK::RenderingOpenGL2 X11::X11 benchmark::benchmark)
target_include_directories(BenchmarkTextureRendering PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
vtk_module_autoinit(TARGETS BenchmarkTextureRendering MODULES VTK::RenderingOpenGL2)
lumen_set_warnings(BenchmarkTextureRendering)
add_dependencies(benchmarks BenchmarkTextureRendering)

add_executable(BenchmarkPhantom BenchmarkPhantom.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx)
target_link_libraries(BenchmarkPhantom PRIVATE Lumen::Phantom benchmark::benchmark)
lumen_set_warnings(BenchmarkPhantom)
add_dependencies(benchmarks BenchmarkPhantom)

add_executable(BenchmarkPath BenchmarkPath.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx)
target_link_libraries(BenchmarkPath PRIVATE Lumen::Path VTK::FiltersCore benchmark::benchmark)
target_include_directories(BenchmarkPath PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
lumen_set_warnings(BenchmarkPath)
add_dependencies(benchmarks BenchmarkPath)

find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKLevelSets ITKImageGradient ITKSmoothing)
add_executable(BenchmarkSegmentation BenchmarkSegmentation.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx)
target_link_libraries(BenchmarkSegmentation PRIVATE Lumen::Segmentation Lumen::Phantom ${ITK_LIBRARIES} benchmark::benchmark)
target_include_directories(BenchmarkSegmentation PRIVATE ${ITK_INCLUDE_DIRS})
target_compile_definitions(BenchmarkSegmentation PRIVATE LUMEN_SHARED_DATA_DIR="${LUMEN_SHARED_DATA_DIR}")
lumen_set_warnings(BenchmarkSegmentation)
add_dependencies(benchmarks BenchmarkSegmentation)

# Frame times of the rendering library's views against a plain actor: run under `xvfb-run -a`.
add_executable(BenchmarkViews BenchmarkViews.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx
  ${PROJECT_SOURCE_DIR}/Testing/Support/lumenOffscreenWindow.cxx)
target_link_libraries(BenchmarkViews PRIVATE Lumen::Rendering Lumen::Pipeline Lumen::Texture Lumen::Path VTK::RenderingOpenGL2 benchmark::benchmark)
target_include_directories(BenchmarkViews PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support
  ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
vtk_module_autoinit(TARGETS BenchmarkViews MODULES VTK::RenderingOpenGL2)
lumen_set_warnings(BenchmarkViews)
add_dependencies(benchmarks BenchmarkViews)

# The endoscope's collision query beside vtkImplicitPolyDataDistance and vtkStaticCellLocator.
add_executable(BenchmarkEndoscope BenchmarkEndoscope.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx)
target_link_libraries(BenchmarkEndoscope PRIVATE Lumen::Rendering VTK::FiltersCore benchmark::benchmark)
target_include_directories(BenchmarkEndoscope PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
lumen_set_warnings(BenchmarkEndoscope)
add_dependencies(benchmarks BenchmarkEndoscope)

# Coverage per frame (ray cast vs depth buffer) and the unfolded view: run under `xvfb-run -a`.
add_executable(BenchmarkCoverage BenchmarkCoverage.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx
  ${PROJECT_SOURCE_DIR}/Testing/Support/lumenOffscreenWindow.cxx)
target_link_libraries(BenchmarkCoverage PRIVATE Lumen::Rendering Lumen::Pipeline Lumen::IO VTK::FiltersModeling VTK::RenderingOpenGL2 X11::X11 benchmark::benchmark)
target_include_directories(BenchmarkCoverage PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
vtk_module_autoinit(TARGETS BenchmarkCoverage MODULES VTK::RenderingOpenGL2)
lumen_set_warnings(BenchmarkCoverage)
add_dependencies(benchmarks BenchmarkCoverage)

# The viewer's fly-through against the offscreen frames: run under `xvfb-run -a`.
add_executable(BenchmarkViewer BenchmarkViewer.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx
  ${PROJECT_SOURCE_DIR}/Testing/Support/lumenOffscreenWindow.cxx)
target_link_libraries(BenchmarkViewer PRIVATE lumenViewer Lumen::Texture Lumen::Path
  VTK::RenderingOpenGL2 benchmark::benchmark)
target_include_directories(BenchmarkViewer PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support
  ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
vtk_module_autoinit(TARGETS BenchmarkViewer MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle
  VTK::GUISupportQt)
lumen_set_warnings(BenchmarkViewer)
add_dependencies(benchmarks BenchmarkViewer)

# What the mesh topology check adds to reading a mesh (lumen::io::ReadMesh beside it).
add_executable(BenchmarkMeshRead BenchmarkMeshRead.cxx lumenBenchmarkMemory.cxx lumenBenchmarkCheck.cxx)
target_link_libraries(BenchmarkMeshRead PRIVATE Lumen::IO Lumen::Mesh VTK::FiltersCore benchmark::benchmark)
target_include_directories(BenchmarkMeshRead PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
lumen_set_warnings(BenchmarkMeshRead)
add_dependencies(benchmarks BenchmarkMeshRead)
