include(GoogleTest)

# How a test executable's own code compiles.
# - GoogleTest's header costs more to parse than most test files, so each
#   suite parses it once. With the header precompiled, GCC 12 reports
#   std::string's operator+ as copying out of bounds (-Warray-bounds,
#   -Wstringop-overflow: false positives inside <string>, also seen in
#   canonical/mir#2987); the sanitizer suite checks the tests' bounds.
# - In the sanitizer build the tests' code compiles at -O0, two to three
#   times faster under ASan and UBSan; the libraries they test keep -O2.
function(volfocus_test_compile_options name)
  if(name STREQUAL "volfocus_gtest_pch")
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h>)
  else()
    target_precompile_headers(${name} REUSE_FROM volfocus_gtest_pch)
  endif()
  # What several suites share: support/ChildProcess.h (real processes),
  # support/Sanitizers.h (whether the tree is the sanitizer one).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-stringop-overflow>
                                         $<$<BOOL:${VOLFOCUS_SANITIZE}>:-O0>)
endfunction()

# volfocus_add_test(NAME LABEL SOURCES... LIBS ... [PER_VOXEL_SOURCES ...]
#                   [COST SECONDS]): one executable per suite; every test case
# becomes a ctest test carrying LABEL (pure, gl, e2e).
# - PER_VOXEL_SOURCES: test files whose own loops visit every voxel or
#   sample of a full-size volume keep -O2 in the sanitizer build too (at
#   -O0 under ASan they took 1.7 to 2.5 times as long), without the
#   precompiled header, which was compiled at -O0 there.
# - COST: a test case's seconds, for suites whose cases each take tens of
#   seconds, so that ctest starts them first on a clean clone (with no
#   timings kept yet) rather than last, alone on one core.
function(volfocus_add_test name label)
  cmake_parse_arguments(ARG "" "COST" "SOURCES;LIBS;PER_VOXEL_SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_PER_VOXEL_SOURCES})
  if(VOLFOCUS_SANITIZE AND ARG_PER_VOXEL_SOURCES)
    set_source_files_properties(${ARG_PER_VOXEL_SOURCES} TARGET_DIRECTORY ${name}
                                PROPERTIES COMPILE_OPTIONS -O2 SKIP_PRECOMPILE_HEADERS ON)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main volfocus_warnings)
  volfocus_test_compile_options(${name})
  target_compile_definitions(${name} PRIVATE
    VOLFOCUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VOLFOCUS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  # ctest starts the costliest tests first; on a clean clone, with no timings
  # kept yet, the kiosk's e2e tests are the ones that take seconds each.
  set(cost 0)
  if(DEFINED ARG_COST)
    set(cost ${ARG_COST})
  elseif(label STREQUAL "e2e")
    set(cost 10)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} COST ${cost} DISCOVERY_TIMEOUT 60)
endfunction()

# GoogleTest's precompiled header, compiled once and reused by every suite
# (REUSE_FROM): 24 suites compiled it each, 3 to 6 s of GCC apiece.
add_library(volfocus_gtest_pch OBJECT support/GtestPch.cpp)
target_link_libraries(volfocus_gtest_pch PRIVATE GTest::gtest volfocus_warnings)
volfocus_test_compile_options(volfocus_gtest_pch)

# The README's layer table, checked on the source tree (reads files only).
volfocus_add_test(LayerIncludeTest pure SOURCES layers/LayerIncludeTest.cpp)

foreach(suite core io inbox outbox render input kiosk systemd fuzz reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
