# The systemd/ folder's units, sysusers file and udev rules, as systemd-analyze
# and systemd-sysusers read them; the units' ExecStart point at the built binaries.
volfocus_add_test(SystemdUnitTest pure
  SOURCES SystemdUnitTest.cpp
  LIBS volfocus::core)
target_compile_definitions(SystemdUnitTest PRIVATE VOLFOCUS_KIOSK_BINARY="$<TARGET_FILE:volfocus-kiosk>"
  VOLFOCUS_INBOX_BINARY="$<TARGET_FILE:volfocus-inbox>" VOLFOCUS_OUTBOX_BINARY="$<TARGET_FILE:volfocus-outbox>")
add_dependencies(SystemdUnitTest volfocus-kiosk volfocus-inbox volfocus-outbox)
