# kiosk/: the app (kiosk/app), thin on top of everything, and its services
# here, without SDL or GL. kiosk/ui is the pure part (no SDL, no GL): the
# Scene, commands, layout and the UI state machine.
add_library(volfocus_ui
  ui/CaseSelection.cpp
  ui/DeviceBinding.cpp
  ui/ExploreMode.cpp
  ui/ModeMenu.cpp
  ui/JoystickScript.cpp
  ui/Measurement.cpp
  ui/FocusHereTool.cpp
  ui/MeasureTool.cpp
  ui/PaneScreen.cpp
  ui/PointerGesture.cpp
  ui/SessionFile.cpp
  ui/Scene.cpp
  ui/SceneText.cpp
  ui/ScreenLayout.cpp
  ui/UiMachine.cpp
)
add_library(volfocus::ui ALIAS volfocus_ui)
target_include_directories(volfocus_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(volfocus_ui PUBLIC volfocus::core volfocus::input_event PRIVATE volfocus_warnings)

# The app's parts that need neither SDL nor GL, each tested on its own
# (tests/kiosk/KioskTest): case loading, log redaction, sessions played and
# recorded, the state directory, frame timing, the systemd watchdog, the
# case library's watch.
add_library(volfocus_kiosk
  CaseLibraryWatcher.cpp
  CaseLoader.cpp
  FrameTiming.cpp
  LogRedactor.cpp
  PacsSend.cpp
  SessionPlayer.cpp
  SessionRecorder.cpp
  StatusFile.cpp
  SystemdNotify.cpp
  SystemdWatchdog.cpp
  ViewStateStore.cpp
)
add_library(volfocus::kiosk ALIAS volfocus_kiosk)
target_link_libraries(volfocus_kiosk PUBLIC volfocus::ui volfocus::io PRIVATE volfocus_warnings)

# The app (kiosk/app): SDL2 with a GLES 3 context, SDL2_ttf for text.
# Defined here, not in kiosk/app, so that the binary stays
# build/kiosk/volfocus-kiosk (scripts/demo.sh, bench/kiosk).
find_package(SDL2 REQUIRED)
find_package(SDL2_ttf REQUIRED)
# Its 2D painter's shaders are shaders/ui-painter.*, embedded by src/render.
add_executable(volfocus-kiosk
  app/FrameClock.cpp
  app/Kiosk.cpp
  app/KioskInputs.cpp
  app/KioskLibrary.cpp
  app/KioskMain.cpp
  app/KioskOptions.cpp
  app/KioskScreens.cpp
  app/PaneRenderer.cpp
  app/ResourceReport.cpp
  app/ShownCase.cpp
  app/UiPainter.cpp
  app/VirtualJoystick.cpp)
target_link_libraries(volfocus-kiosk PRIVATE
  volfocus::kiosk volfocus::ui volfocus::input volfocus::render volfocus::io SDL2::SDL2 SDL2_ttf::SDL2_ttf volfocus_warnings)
install(TARGETS volfocus-kiosk RUNTIME DESTINATION bin)

# systemd integration: the service, its user and the udev rule for the input
# devices (systemd/).
install(FILES ${PROJECT_SOURCE_DIR}/systemd/volfocus-kiosk.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/volfocus.sysusers.conf DESTINATION lib/sysusers.d RENAME volfocus.conf)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/70-volfocus-input.rules DESTINATION lib/udev/rules.d)
