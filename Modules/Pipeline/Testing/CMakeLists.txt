# The pipeline layer's promises: the same files whichever way a run is made, and progress and
# cancel timed per stage (so these cases run alone on the machine's cores).
lumen_add_gtest(lumenPipelineTests
  SOURCES
    TestPipeline.cxx
    TestPipelineCancel.cxx
  LIBRARIES Lumen::Pipeline
  TIMEOUT 600
  RUN_SERIAL)
# The tube meshes of the path tests.
target_include_directories(lumenPipelineTests PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Path/Testing)
target_compile_definitions(lumenPipelineTests PRIVATE
  LUMEN_RUN_DIGESTS="${PROJECT_SOURCE_DIR}/Testing/Data/run-phantom-medium.sha256")
add_dependencies(lumenPipelineTests lumen)
