cmake_minimum_required(VERSION 3.25)
project(VolFocus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Debug information of the RelWithDebInfo build: line tables (-g1) give every
# backtrace, profile and sanitizer report its file and line, and compile in
# about two thirds of the time of full -g, which adds what a debugger shows of
# variables and types.
set(VOLFOCUS_DEBUG_INFO lines CACHE STRING "Debug information in RelWithDebInfo: lines (-g1) or full (-g)")
set_property(CACHE VOLFOCUS_DEBUG_INFO PROPERTY STRINGS lines full)
if(VOLFOCUS_DEBUG_INFO STREQUAL "lines")
  string(REGEX REPLACE "(^| )-g( |$)" "\\1-g1\\2" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
elseif(NOT VOLFOCUS_DEBUG_INFO STREQUAL "full")
  message(FATAL_ERROR "VOLFOCUS_DEBUG_INFO is lines or full, not '${VOLFOCUS_DEBUG_INFO}'.")
endif()

option(VOLFOCUS_WERROR "Treat compiler warnings as errors" ON)
option(VOLFOCUS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VOLFOCUS_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(VOLFOCUS_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VOLFOCUS_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)

if(VOLFOCUS_SANITIZE OR VOLFOCUS_FUZZ)
  # Any UB report fails the test that caused it instead of scrolling past.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  # Contract checks (core/Assert.h) on, as in a debug build.
  add_compile_definitions(VOLFOCUS_ASSERTS)
endif()
if(VOLFOCUS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VOLFOCUS_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: configure with CXX=clang++.")
  endif()
  # libFuzzer's coverage in every library a target reaches, not only in the
  # target's own file, so that the fuzzer is steered by the parser's
  # branches. The sanitizers' runtime answers the hooks in the test
  # executables, which share the tree (scripts/build.sh --sanitize).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# One place for the warning set, applied to every target of the project.
add_library(volfocus_warnings INTERFACE)
target_compile_options(volfocus_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference
  $<$<BOOL:${VOLFOCUS_WERROR}>:-Werror>)

find_package(glm REQUIRED)

# Layers, bottom up. Each folder is one library; dependencies point down only
# (README.md, "Layers").
add_subdirectory(src/core)
foreach(layer src/io src/inbox src/outbox src/render input kiosk)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

if(VOLFOCUS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(VOLFOCUS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
