# The viewer's QTest suite: each test function is one ctest case (run under Xvfb, one at a time
# with the other tests that open a display).
add_executable(lumenViewerTests TestViewer.cxx)
set_target_properties(lumenViewerTests PROPERTIES AUTOMOC ON)
target_link_libraries(lumenViewerTests PRIVATE lumenViewer Qt5::Test Lumen::IO VTK::TestingRendering
  VTK::FiltersSources)
target_include_directories(lumenViewerTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
target_compile_definitions(lumenViewerTests PRIVATE
  LUMEN_TEST_BASELINE_DIR="${PROJECT_SOURCE_DIR}/Testing/Data/Baseline"
  LUMEN_TEST_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/Testing/Fuzz/corpus")
vtk_module_autoinit(TARGETS lumenViewerTests MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle
  VTK::GUISupportQt)
lumen_set_warnings(lumenViewerTests)
foreach(name
    phantomRunsAndFlies keysSwitchTheFiveViews seedPlacedByClickInAxialSlice
    bookmarksAndKeyframesSurviveSaveAndReopen cancelKeepsWhatWasLoaded
    eventLoopAnswersWhileAStageRuns badInputsGiveMessages modelViewMatchesBaseline
    screenshotAndReadout filesDroppedOnTheViewsOpen timeBudgetSpacesTheWork
    organPresetFillsThePanel)
  add_test(NAME viewer.${name} COMMAND lumenViewerTests ${name})
  set_tests_properties(viewer.${name} PROPERTIES LABELS "viewer;rendering" TIMEOUT 600
    RESOURCE_LOCK display)
endforeach()
set_tests_properties(viewer.cancelKeepsWhatWasLoaded viewer.eventLoopAnswersWhileAStageRuns
  PROPERTIES RUN_SERIAL TRUE)
