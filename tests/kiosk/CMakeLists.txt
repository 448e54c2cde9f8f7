volfocus_add_test(UiTest pure
  SOURCES UiMachineTest.cpp DeviceReachabilityTest.cpp SceneTextTest.cpp SessionFileTest.cpp
  LIBS volfocus::ui)

# Runs the real kiosk binary (SDL offscreen driver, EGL, llvmpipe).
volfocus_add_test(KioskE2ETest e2e
  SOURCES KioskE2ETest.cpp
  LIBS volfocus::io)
target_compile_definitions(KioskE2ETest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>")
add_dependencies(KioskE2ETest volfocus-kiosk)

volfocus_add_test(SystemdUnitTest pure
  SOURCES SystemdUnitTest.cpp
  LIBS volfocus::core)
target_compile_definitions(SystemdUnitTest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>")
add_dependencies(SystemdUnitTest volfocus-kiosk)
