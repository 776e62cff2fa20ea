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

# The airway and colon phantoms through the surface and path stages.
lumen_add_gtest(lumenOrganPhantomTests
  SOURCES
    TestOrganPhantoms.cxx
  LIBRARIES Lumen::Pipeline)

# The bronchial tree segmented with the airway preset (minutes).
lumen_add_gtest(lumenOrganPhantomHeavyTests
  SOURCES
    TestOrganPhantomsHeavy.cxx
  LIBRARIES Lumen::Pipeline
  LABELS heavy
  TIMEOUT 1200)
