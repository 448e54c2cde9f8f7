# input/: devices -> InputEvent. May use src/core, SDL2 and libevdev; never
# GL, render or io.
find_package(SDL2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(VOLFOCUS_EVDEV REQUIRED IMPORTED_TARGET GLOBAL libevdev)

# The vocabulary alone, without SDL or libevdev: what the UI state machine
# (kiosk/ui) sees of the devices.
add_library(volfocus_input_event
  AxisResponse.cpp
  InputEvent.cpp
)
add_library(volfocus::input_event ALIAS volfocus_input_event)
target_include_directories(volfocus_input_event PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(volfocus_input_event PUBLIC volfocus::core PRIVATE volfocus_warnings)

add_library(volfocus_input
  EvdevDevice.cpp
  EvdevRecording.cpp
  SdlInput.cpp
  SpaceMouse.cpp
)
add_library(volfocus::input ALIAS volfocus_input)
target_link_libraries(volfocus_input
  PUBLIC volfocus::input_event SDL2::SDL2 PkgConfig::VOLFOCUS_EVDEV
  PRIVATE volfocus_warnings)

# Captures a real device's stream in the recording format, for tests.
add_executable(volfocus-evdev-record cli/RecordMain.cpp)
target_link_libraries(volfocus-evdev-record PRIVATE volfocus::input volfocus_warnings)
install(TARGETS volfocus-evdev-record RUNTIME DESTINATION bin)
