# libFuzzer targets for every reader that parses bytes itself or hands a header to a library
# (README, "Fuzzing"). Built by the `fuzz` preset (clang, LUMEN_FUZZING=ON); each runs a fixed
# number of inputs from its seed corpus in corpus/<reader>/ as a ctest case labelled `fuzz`.
# New inputs it finds go to the build tree, never into the repository's corpus.
set(LUMEN_FUZZ_RUNS 4000 CACHE STRING "Inputs each fuzz test runs (ctest label fuzz)")

add_custom_target(lumenFuzzers)

# lumen_add_fuzzer(<name> SOURCE <file> CORPUS <folder> LIBRARIES ... [DEFINITIONS ...]
#                  [RUNS n])
function(lumen_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE;CORPUS;RUNS" "LIBRARIES;DEFINITIONS" ${ARGN})
  set(target Fuzz${name})
  add_executable(${target} ${ARG_SOURCE})
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  lumen_set_warnings(${target})
  add_dependencies(lumenFuzzers ${target})
  if(NOT ARG_RUNS)
    set(ARG_RUNS ${LUMEN_FUZZ_RUNS})
  endif()
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${ARG_CORPUS})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name})
  file(MAKE_DIRECTORY ${found} ${artifacts})
  # The first corpus folder is where libFuzzer writes what it finds; the seeds are read only.
  add_test(NAME fuzz.${name}
    COMMAND ${target} -runs=${ARG_RUNS} -seed=1 -max_len=4096 -timeout=20 -rss_limit_mb=3072
      -artifact_prefix=${artifacts}/ ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${ARG_CORPUS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/CMake/sanitizers/lsan.supp:print_suppressions=0")
endfunction()

lumen_add_fuzzer(ObjBin SOURCE FuzzObjBin.cxx CORPUS objbin LIBRARIES Lumen::IO)
lumen_add_fuzzer(3DS SOURCE FuzzMesh.cxx CORPUS 3ds LIBRARIES Lumen::IO
  DEFINITIONS LUMEN_FUZZ_EXTENSION=".3ds")
lumen_add_fuzzer(NRRD SOURCE FuzzVolume.cxx CORPUS nrrd LIBRARIES Lumen::IO
  DEFINITIONS LUMEN_FUZZ_EXTENSION=".nrrd")
lumen_add_fuzzer(MetaImage SOURCE FuzzVolume.cxx CORPUS metaimage LIBRARIES Lumen::IO
  DEFINITIONS LUMEN_FUZZ_EXTENSION=".mha")
lumen_add_fuzzer(NIfTI SOURCE FuzzVolume.cxx CORPUS nifti LIBRARIES Lumen::IO
  DEFINITIONS LUMEN_FUZZ_EXTENSION=".nii")
lumen_add_fuzzer(DICOM SOURCE FuzzVolume.cxx CORPUS dicom LIBRARIES Lumen::IO
  DEFINITIONS LUMEN_FUZZ_EXTENSION=".dcm" LUMEN_FUZZ_FOLDER)
lumen_add_fuzzer(SliceStack SOURCE FuzzSliceStack.cxx CORPUS slices LIBRARIES Lumen::IO)
lumen_add_fuzzer(Seeds SOURCE FuzzSeeds.cxx CORPUS seeds LIBRARIES Lumen::Segmentation)
lumen_add_fuzzer(RunParameters SOURCE FuzzRunParameters.cxx CORPUS run-parameters
  LIBRARIES Lumen::Pipeline)
