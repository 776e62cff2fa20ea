# Lumen::Phantom — the synthetic upper-GI phantom with exact ground truth.
lumen_add_module(Phantom
  SOURCES
    lumenPhantom.cxx
    lumenPhantomAnatomy.cxx
    lumenPhantomInternal.cxx
    lumenPhantomTubes.cxx
    lumenPhantomAirway.cxx
    lumenPhantomColon.cxx
    lumenPhantomOrgans.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
  PRIVATE_DEPENDS
    VTK::CommonCore
    VTK::CommonDataModel)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
