# The inbox (issue 15): the real volfocus-inbox binary receiving from DCMTK's
# storescu and echoscu, a DCMTK sender that tampers with its requests, and
# Orthanc; the importer binary gives the checksum a received case must have.
find_package(DCMTK REQUIRED)

# An e2e suite that runs volfocus-inbox beside the importer.
function(volfocus_add_inbox_e2e_test name)
  volfocus_add_test(${name} e2e SOURCES ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
  target_compile_definitions(${name} PRIVATE VOLFOCUS_INBOX_BINARY="$<TARGET_FILE:volfocus-inbox>"
    VOLFOCUS_IMPORT_BINARY="$<TARGET_FILE:volfocus-import>")
  add_dependencies(${name} volfocus-inbox volfocus-import)
endfunction()

volfocus_add_inbox_e2e_test(InboxE2ETest LIBS volfocus::io DCMTK::dcmnet DCMTK::dcmdata)
# Orthanc (Debian's orthanc package) as the PACS, driven over its REST API with curl.
volfocus_add_inbox_e2e_test(OrthancE2ETest LIBS volfocus::io)

# The object checks alone, on real files that DCMTK edits (no network).
volfocus_add_test(ReceivedObjectTest pure
  SOURCES ReceivedObjectTest.cpp
  LIBS volfocus::inbox DCMTK::dcmdata)
target_include_directories(ReceivedObjectTest PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
# Under load and attack (issue 28): held connections, floods, crashes, concurrent pushes.
volfocus_add_inbox_e2e_test(InboxLoadE2ETest LIBS volfocus::io DCMTK::dcmdata)
