# kiosk/: the app, thin on top of everything. kiosk/ui is the pure part (no
# SDL, no GL): the Scene, commands, layout and the UI state machine.
add_library(volfocus_ui
  ui/DeviceBinding.cpp
  ui/JoystickScript.cpp
  ui/SessionFile.cpp
  ui/Scene.cpp
  ui/SceneText.cpp
  ui/ScreenLayout.cpp
  ui/UiMachine.cpp
)
add_library(volfocus::ui ALIAS volfocus_ui)
target_include_directories(volfocus_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(volfocus_ui PUBLIC volfocus::core volfocus::input_event PRIVATE volfocus_warnings)

# The app. SDL2 with a GLES 3 context, SDL2_ttf for text.
find_package(SDL2 REQUIRED)
find_package(SDL2_ttf REQUIRED)
file(GLOB VOLFOCUS_KIOSK_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl)
set(VOLFOCUS_KIOSK_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/KioskShaders.cpp)
add_custom_command(
  OUTPUT ${VOLFOCUS_KIOSK_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${VOLFOCUS_KIOSK_SHADER_CPP} "-DINPUTS=${VOLFOCUS_KIOSK_SHADERS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/EmbedText.cmake
  DEPENDS ${VOLFOCUS_KIOSK_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/EmbedText.cmake
  COMMENT "Embedding kiosk/shaders/*.glsl"
  VERBATIM)

add_executable(volfocus-kiosk
  Kiosk.cpp
  KioskMain.cpp
  KioskOptions.cpp
  KioskScreens.cpp
  Overlay.cpp
  SystemdNotify.cpp
  ${VOLFOCUS_KIOSK_SHADER_CPP})
target_link_libraries(volfocus-kiosk PRIVATE
  volfocus::ui volfocus::input volfocus::render volfocus::io SDL2::SDL2 SDL2_ttf::SDL2_ttf volfocus_warnings)
install(TARGETS volfocus-kiosk RUNTIME DESTINATION bin)

# systemd integration: the service, its user and the udev rule for the input
# devices (systemd/).
install(FILES ${PROJECT_SOURCE_DIR}/systemd/volfocus-kiosk.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/volfocus.sysusers.conf DESTINATION lib/sysusers.d RENAME volfocus.conf)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/70-volfocus-input.rules DESTINATION lib/udev/rules.d)
