# kiosk/: the app, thin on top of everything. kiosk/ui is the pure part (no
# SDL, no GL): the Scene, commands, layout and the UI state machine.
add_library(volfocus_ui
  ui/DeviceBinding.cpp
  ui/Scene.cpp
  ui/SceneText.cpp
  ui/ScreenLayout.cpp
  ui/UiMachine.cpp
)
add_library(volfocus::ui ALIAS volfocus_ui)
target_include_directories(volfocus_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(volfocus_ui PUBLIC volfocus::core volfocus::input_event PRIVATE volfocus_warnings)
