# Lumen::Core — shared types every stage uses: errors, progress/cancel, logging, atomic output,
# strict JSON parameters, the image's physical frame. No VTK, ITK or Qt here.
lumen_add_module(Core
  SOURCES
    lumenGeometry.cxx
    lumenJson.cxx
    lumenLog.cxx
    lumenMemory.cxx
    lumenOutput.cxx
    lumenParse.cxx
    lumenProgress.cxx
  PUBLIC_DEPENDS
    Eigen3::Eigen
    nlohmann_json::nlohmann_json)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
