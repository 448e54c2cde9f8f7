include(GoogleTest)

# volfocus_add_test(NAME LABEL SOURCES... LIBS ...): one executable per
# suite; every test case becomes a ctest test carrying LABEL (pure, gl, e2e).
function(volfocus_add_test name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main volfocus_warnings)
  target_compile_definitions(${name} PRIVATE
    VOLFOCUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VOLFOCUS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# The README's layer table, checked on the source tree (reads files only).
volfocus_add_test(LayerIncludeTest pure SOURCES layers/LayerIncludeTest.cpp)

foreach(suite core io render input kiosk fuzz reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
