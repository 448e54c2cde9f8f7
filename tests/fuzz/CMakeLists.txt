# One fuzz target per parser. Each becomes `<name>-replay`, which ctest runs
# over the target's seed corpus and its regressions (every crash the fuzzer
# found), so they stay fixed. With VOLFOCUS_FUZZ (clang, the sanitizer tree
# of scripts/build.sh --sanitize) each also becomes a libFuzzer binary
# `<name>-fuzzer` for scripts/fuzz.sh; the target `fuzzers` builds them all.
#
# volfocus_add_fuzz_target(NAME SOURCE LIBS... [DATA dirs...])
if(VOLFOCUS_FUZZ)
  add_custom_target(fuzzers)
endif()
function(volfocus_add_fuzz_target name source)
  cmake_parse_arguments(ARG "" "" "LIBS;DATA" ${ARGN})
  if(VOLFOCUS_FUZZ)
    add_executable(${name}-fuzzer ${source})
    target_compile_options(${name}-fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_options(${name}-fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name}-fuzzer PRIVATE ${ARG_LIBS})
    add_dependencies(fuzzers ${name}-fuzzer)
  endif()
  add_executable(${name}-replay ${source} FuzzReplayMain.cpp)
  target_link_libraries(${name}-replay PRIVATE ${ARG_LIBS} volfocus_warnings)
  add_test(NAME FuzzReplayTest.${name}
           COMMAND ${name}-replay
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${ARG_DATA})
  set_tests_properties(FuzzReplayTest.${name} PROPERTIES LABELS pure)
endfunction()

volfocus_add_fuzz_target(lut LutFuzz.cpp LIBS volfocus::core)
volfocus_add_fuzz_target(preset PresetFuzz.cpp LIBS volfocus::core)
if(TARGET volfocus::io)
  volfocus_add_fuzz_target(json JsonFuzz.cpp LIBS volfocus::io)
  volfocus_add_fuzz_target(dicom DicomFuzz.cpp LIBS volfocus::io
                           DATA ${PROJECT_SOURCE_DIR}/../shared/data/dicom)
  volfocus_add_fuzz_target(jpeg2000 Jpeg2000Fuzz.cpp LIBS volfocus::io)
  volfocus_add_fuzz_target(sna SnapshotFuzz.cpp LIBS volfocus::io)
  volfocus_add_fuzz_target(vol VolFuzz.cpp LIBS volfocus::io)
  volfocus_add_fuzz_target(casejson CaseJsonFuzz.cpp LIBS volfocus::io)
endif()
if(TARGET volfocus::inbox)
  volfocus_add_fuzz_target(dicomstore ReceivedObjectFuzz.cpp LIBS volfocus::inbox
                           DATA ${PROJECT_SOURCE_DIR}/../shared/data/dicom)
endif()
if(TARGET volfocus::input)
  volfocus_add_fuzz_target(evdev EvdevRecordingFuzz.cpp LIBS volfocus::input
                           DATA ${PROJECT_SOURCE_DIR}/tests/input/data ${PROJECT_SOURCE_DIR}/tests/kiosk/data)
endif()
if(TARGET volfocus::ui)
  volfocus_add_fuzz_target(session SessionFuzz.cpp LIBS volfocus::ui)
  volfocus_add_fuzz_target(view ViewStateFuzz.cpp LIBS volfocus::ui)
endif()
