# Reliability (issue 6): faults of the storage the kiosk writes and reads,
# crash recovery under SIGKILL, and a long soak of the real kiosk binary.

# Faults at the io/core level: full and read-only state directories.
volfocus_add_test(StorageFaultTest pure
  SOURCES StorageFaultTest.cpp
  LIBS volfocus::io)
target_include_directories(StorageFaultTest PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)

# The clock jumping: every clock the kiosk runs on is the monotonic one.
volfocus_add_test(ClockSourceTest pure
  SOURCES ClockSourceTest.cpp
  LIBS volfocus::core)

# Runs the real kiosk binary (SDL offscreen driver, EGL, llvmpipe) and kills it.
volfocus_add_test(CrashRecoveryE2ETest e2e
  SOURCES CrashRecoveryE2ETest.cpp
  LIBS volfocus::ui volfocus::io)
target_compile_definitions(CrashRecoveryE2ETest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>")
add_dependencies(CrashRecoveryE2ETest volfocus-kiosk)

# The systemd watchdog: a hung frame stops the pings (real notify socket).
volfocus_add_test(WatchdogE2ETest e2e
  SOURCES WatchdogE2ETest.cpp
  LIBS volfocus::core)
target_compile_definitions(WatchdogE2ETest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>")
add_dependencies(WatchdogE2ETest volfocus-kiosk)

# Patient names and IDs never reach the log (the kiosk's stderr, the journal).
volfocus_add_test(LogPrivacyE2ETest e2e
  SOURCES LogPrivacyE2ETest.cpp
  LIBS volfocus::ui volfocus::io)
target_compile_definitions(LogPrivacyE2ETest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>")
add_dependencies(LogPrivacyE2ETest volfocus-kiosk)

# The soak is one long test, labelled e2e and soak so that CI can pick it
# (ctest -L soak) or leave it out (ctest -LE soak).
add_executable(SoakE2ETest SoakE2ETest.cpp)
target_link_libraries(SoakE2ETest PRIVATE volfocus::ui volfocus::io GTest::gtest_main volfocus_warnings)
volfocus_test_compile_options(SoakE2ETest)
target_compile_definitions(SoakE2ETest PRIVATE VOLFOCUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>")
add_dependencies(SoakE2ETest volfocus-kiosk)
add_test(NAME SoakE2ETest COMMAND SoakE2ETest)
set_tests_properties(SoakE2ETest PROPERTIES LABELS "e2e;soak" COST 100 TIMEOUT 1200)
