# Lumen::IO — reading and writing volumes, meshes and textures; the ITK->VTK image hand-over
# (lumenITKVTKBridge.h, the one header with ITK in it, used by later stages too); the adapter
# every stage runs a VTK filter through (lumenVTKFilter.h: progress, cancel, errors).
lumen_add_module(IO
  SOURCES
    lumen3DSCheck.cxx
    lumenBMPCheck.cxx
    lumenChildProcessRead.cxx
    lumenDicomCheck.cxx
    lumenDicomImageCheck.cxx
    lumenDicomInflate.cxx
    lumenMeshIO.cxx
    lumenMetaImageCheck.cxx
    lumenObjBin.cxx
    lumenPNGCheck.cxx
    lumenTextureIO.cxx
    lumenTIFFCheck.cxx
    lumenVolumeIO.cxx
    lumenVolumeSize.cxx
    lumenVTKFilter.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    VTK::CommonCore
    VTK::CommonDataModel
    ITKCommon
  PRIVATE_DEPENDS
    VTK::CommonExecutionModel
    VTK::CommonTransforms
    VTK::FiltersCore
    VTK::FiltersGeneral
    VTK::IOGeometry
    VTK::IOImage
    VTK::IOImport
    VTK::IOLegacy
    VTK::IOPLY
    VTK::IOXML
    VTK::RenderingCore
    VTK::RenderingOpenGL2
    ITKIOImageBase
    ITKIOGDCM
    gdcmCommon
    ITKIONRRD
    ITKIOMeta
    ITKIONIFTI
    ITKniftiio
    ITKIOPNG
    PNG::PNG
    ZLIB::ZLIB
    ITKIOJPEG
    ITKIOBMP
    ITKIOTIFF)

# ITK's headers bundle their own Eigen (3.3) under the same include guards as the system Eigen
# (3.4) that Lumen::Core uses; a file that includes both would mix them and fail to compile. This
# makes ITK's headers use the system Eigen too, for every target that links Lumen::IO.
target_compile_definitions(lumenIO PUBLIC ITK_USE_SYSTEM_EIGEN)

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
