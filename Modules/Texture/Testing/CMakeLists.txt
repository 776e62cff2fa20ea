lumen_add_gtest(lumenTextureTests
  SOURCES
    TestLappedTexture.cxx
    TestLappedTextureDigest.cxx
    TestMucosaTexture.cxx
  LIBRARIES
    Lumen::Texture
    VTK::FiltersSources
    VTK::FiltersCore)

# Progress gaps and abort latency of the filter on a 4M-triangle tube: timed, so alone on the
# machine's cores.
lumen_add_gtest(lumenTextureTimingTests
  SOURCES
    TestLappedTextureFilterProgress.cxx
  LIBRARIES
    Lumen::Texture
  RUN_SERIAL)
