# Lumen::Segmentation — speed images, level-set evolution in a growing box, mask comparison.
# ITK is used by three sources only (lumenSpeedImage.cxx, lumenSpeedImageFile.cxx,
# lumenLevelSetEvolution.cxx); the public
# header has no ITK in it.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKLevelSets ITKImageGradient ITKSmoothing
  ITKImageFeature ITKImageGrid ITKImageFunction ITKVTK)
lumen_add_module(Segmentation
  SOURCES
    lumenLeakTexture.cxx
    lumenLevelSetEvolution.cxx
    lumenMaskPieces.cxx
    lumenMaskComparison.cxx
    lumenPartialVolume.cxx
    lumenSegmentation.cxx
    lumenSegmentationJoin.cxx
    lumenSegmentationParameters.cxx
    lumenSegmentationResample.cxx
    lumenSpeedImage.cxx
    lumenSpeedImageFile.cxx
  PUBLIC_DEPENDS
    Lumen::Core
    Lumen::IO
    VTK::CommonCore
    VTK::CommonDataModel
  PRIVATE_DEPENDS
    VTK::ImagingCore
    VTK::ImagingMorphological
    ${ITK_LIBRARIES})
target_include_directories(lumenSegmentation PRIVATE ${ITK_INCLUDE_DIRS})

if(LUMEN_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
