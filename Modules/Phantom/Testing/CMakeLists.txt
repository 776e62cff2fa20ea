lumen_add_gtest(lumenPhantomTests
  SOURCES
    TestPhantomAnatomy.cxx
    TestPhantom.cxx
    TestPhantomOrgans.cxx
  LIBRARIES Lumen::Phantom VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore VTK::IOXML)
