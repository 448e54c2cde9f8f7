volfocus_add_test(UiTest pure
  SOURCES UiMachineTest.cpp DeviceReachabilityTest.cpp SceneCommandTest.cpp SceneTextTest.cpp SessionFileTest.cpp
          FramingTest.cpp MeasureModeTest.cpp ExploreModeTest.cpp FocusHereTest.cpp ModeReachTest.cpp ModeMenuTest.cpp
  LIBS volfocus::ui)

# Runs the real kiosk binary (SDL offscreen driver, EGL, llvmpipe).
volfocus_add_test(KioskE2ETest e2e
  SOURCES KioskE2ETest.cpp
  LIBS volfocus::io volfocus::ui)
target_compile_definitions(KioskE2ETest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>"
  VOLFOCUS_IMPORT_BINARY="$<TARGET_FILE:volfocus-import>" VOLFOCUS_OUTBOX_BINARY="$<TARGET_FILE:volfocus-outbox>")
add_dependencies(KioskE2ETest volfocus-kiosk volfocus-import volfocus-outbox)

# The font the kiosk draws with, measured through SDL_ttf (no window).
find_package(SDL2 REQUIRED)
find_package(SDL2_ttf REQUIRED)
volfocus_add_test(LegibilityTest pure
  SOURCES LegibilityTest.cpp
  LIBS volfocus::ui SDL2_ttf::SDL2_ttf SDL2::SDL2)

# The kiosk's parts without SDL or GL (kiosk/CMakeLists.txt: volfocus_kiosk).
volfocus_add_test(KioskTest pure
  SOURCES CaseLibraryWatcherTest.cpp CaseLoaderTest.cpp FrameTimingTest.cpp LogRedactorTest.cpp PacsSendTest.cpp SessionPlayerTest.cpp StatusFileTest.cpp
          SystemdWatchdogTest.cpp ViewStateStoreTest.cpp
  LIBS volfocus::kiosk)
