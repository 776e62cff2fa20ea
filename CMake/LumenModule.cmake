# Helpers that give every stage library the same shape: target lumen<Stage>, alias Lumen::<Stage>,
# headers beside the sources, the same warnings.

function(lumen_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# lumen_add_module(<Stage> SOURCES ... [PUBLIC_DEPENDS ...] [PRIVATE_DEPENDS ...])
function(lumen_add_module stage)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  set(target lumen${stage})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(Lumen::${stage} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  lumen_set_warnings(${target})
endfunction()

# lumen_add_gtest(<name> SOURCES ... LIBRARIES ... [LABELS ...] [TIMEOUT s] [RESOURCE_LOCK name]
#                 [RUN_SERIAL])
# One executable per module's tests; each TEST() becomes one ctest case. RUN_SERIAL: the cases
# run with nothing else beside them (tests that time progress or a cancel).
function(lumen_add_gtest name)
  cmake_parse_arguments(ARG "RUN_SERIAL" "TIMEOUT;RESOURCE_LOCK" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LUMEN_SHARED_DATA_DIR="${LUMEN_SHARED_DATA_DIR}"
    LUMEN_DATA_DIR="${LUMEN_DATA_DIR}"
    LUMEN_TEST_BASELINE_DIR="${PROJECT_SOURCE_DIR}/Testing/Data/Baseline"
    LUMEN_EXECUTABLE="$<TARGET_FILE:lumen>")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Support)
  lumen_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # Under AddressSanitizer a test runs several times slower (a phantom's segmentation through
  # the CLI: 193 s alone, past 300 s beside other sanitized tests); its time limit grows with it.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=address")
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 4")
  endif()
  # The unit tests CI also runs under the sanitizers (LUMEN_SANITIZE_TESTS) are labelled
  # unit-sanitize instead of unit: one label, as gtest_discover_tests cannot pass a list, and
  # `ctest -L unit` still selects them.
  if(NOT ARG_LABELS AND name IN_LIST LUMEN_SANITIZE_TESTS)
    set(ARG_LABELS unit-sanitize)
  elseif(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  set(properties LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
  if(ARG_RUN_SERIAL)
    list(APPEND properties RUN_SERIAL TRUE)
  endif()
  if(ARG_RESOURCE_LOCK)
    # Tests holding the same lock never run at the same time (ctest --parallel).
    list(APPEND properties RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES ${properties})
endfunction()
