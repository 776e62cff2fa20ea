# Lumen::Pipeline — the stages and the whole run as library calls (lumenPipeline.h) with their
# parameters (lumenRunParameters.h, run.json): what `lumen run`, each single-stage command and the
# viewer call, and the segmentation parameter sweep (lumenSweep.h, on all cores or as job files
# for a scheduler, lumenSweepCluster.h). No Qt here.
lumen_add_module(Pipeline
  SOURCES
    lumenPipeline.cxx
    lumenPipelineOutputs.cxx
    lumenRunParameters.cxx
    lumenSweep.cxx
    lumenSweepCluster.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    Lumen::Phantom
    Lumen::Segmentation
    Lumen::Surface
    Lumen::Path
    Lumen::Texture
    VTK::CommonDataModel
  PRIVATE_DEPENDS
    VTK::ImagingMorphological)

if(LUMEN_BUILD_TESTING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Testing/CMakeLists.txt)
  add_subdirectory(Testing)
endif()
