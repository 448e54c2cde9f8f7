# Reliability (issue 6): faults of the storage the kiosk writes and reads,
# crash recovery under SIGKILL, and a long soak of the real kiosk binary.

# Faults at the io/core level: full and read-only state directories.
volfocus_add_test(StorageFaultTest pure
  SOURCES StorageFaultTest.cpp
  LIBS volfocus::io)
target_include_directories(StorageFaultTest PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)

# Runs the real kiosk binary (SDL offscreen driver, EGL, llvmpipe) and kills it.
volfocus_add_test(CrashRecoveryE2ETest e2e
  SOURCES CrashRecoveryE2ETest.cpp
  LIBS volfocus::ui volfocus::io)
target_compile_definitions(CrashRecoveryE2ETest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>")
add_dependencies(CrashRecoveryE2ETest volfocus-kiosk)
