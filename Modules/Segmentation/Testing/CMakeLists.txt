# Lumen::Segmentation tests: parameters, mask metrics, the phantom targets; real CT ones are heavy.
lumen_add_gtest(lumenSegmentationTests
  SOURCES
    TestSegmentation.cxx
    TestSegmentationDigest.cxx
    TestSegmentationResample.cxx
  LIBRARIES
    Lumen::Segmentation
    Lumen::Phantom)
lumen_add_gtest(lumenSegmentationHeavyTests
  SOURCES
    TestSegmentationFluidLevel.cxx
    TestSegmentationPhantom.cxx
    TestSegmentationRealData.cxx
  LIBRARIES
    Lumen::Segmentation
    Lumen::Phantom
  LABELS heavy
  TIMEOUT 900)
