# input/: devices -> InputEvent. May use src/core, SDL2 and libevdev; never
# GL, render or io.
find_package(SDL2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(VOLFOCUS_EVDEV REQUIRED IMPORTED_TARGET GLOBAL libevdev)

add_library(volfocus_input
  AxisResponse.cpp
  EvdevDevice.cpp
  EvdevRecording.cpp
  InputEvent.cpp
  SdlInput.cpp
  SpaceMouse.cpp
)
add_library(volfocus::input ALIAS volfocus_input)
target_include_directories(volfocus_input PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(volfocus_input
  PUBLIC volfocus::core SDL2::SDL2 PkgConfig::VOLFOCUS_EVDEV
  PRIVATE volfocus_warnings)

# Captures a real device's stream in the recording format, for tests.
add_executable(volfocus-evdev-record cli/RecordMain.cpp)
target_link_libraries(volfocus-evdev-record PRIVATE volfocus::input volfocus_warnings)
install(TARGETS volfocus-evdev-record RUNTIME DESTINATION bin)
