# Lumen::Segmentation tests: parameters, mask metrics, the phantom targets; real CT ones are heavy.
lumen_add_gtest(lumenSegmentationTests
  SOURCES
    TestPartialVolume.cxx
    TestSegmentation.cxx
    TestSegmentationDigest.cxx
    TestSegmentationJoin.cxx
    TestSegmentationLeakTexture.cxx
    TestSegmentationResample.cxx
    TestSegmentationSpeedImage.cxx
  LIBRARIES
    Lumen::Segmentation
    Lumen::Phantom
    VTK::ImagingCore)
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
# Cancel latency and progress gaps of Segment() on the medium phantom (about 30 s): timed, so
# heavy and alone on the machine (RUN_SERIAL).
lumen_add_gtest(lumenSegmentationCancelTests
  SOURCES
    TestSegmentationCancel.cxx
  LIBRARIES
    Lumen::Segmentation
    Lumen::Phantom
  LABELS heavy
  RUN_SERIAL)
