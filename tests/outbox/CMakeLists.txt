# The outbox (issue 27): the real volfocus-outbox sending what the io writers
# put into an outbox to Orthanc, the PACS, which the tests start and stop.
find_package(DCMTK REQUIRED)

volfocus_add_test(OutboxE2ETest e2e
  SOURCES OutboxE2ETest.cpp
  LIBS volfocus::io DCMTK::dcmdata)
target_include_directories(OutboxE2ETest PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_compile_definitions(OutboxE2ETest PRIVATE VOLFOCUS_OUTBOX_BINARY="$<TARGET_FILE:volfocus-outbox>"
  VOLFOCUS_IMPORT_EXE="$<TARGET_FILE:volfocus-import>")
add_dependencies(OutboxE2ETest volfocus-outbox volfocus-import)
