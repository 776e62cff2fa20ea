# Lumen::IO tests: ObjBIN, mesh formats, textures, volumes and the ITK->VTK hand-over.
lumen_add_gtest(lumenIOTests
  SOURCES
    TestObjBin.cxx
    TestMeshIO.cxx
    TestTextureIO.cxx
    TestVolumeIO.cxx
    TestVolumeSize.cxx
    TestFuzzRegressions.cxx
    TestDicomCheck.cxx
  LIBRARIES
    Lumen::IO
    VTK::FiltersSources
    VTK::FiltersTexture
    VTK::FiltersGeneral
    VTK::IOImage
    ITKIOImageBase
    ITKIOGDCM)
