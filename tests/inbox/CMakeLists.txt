# The inbox (issue 15): the real volfocus-inbox binary receiving from DCMTK's
# storescu and echoscu, a DCMTK sender that tampers with its requests, and
# Orthanc; the importer binary gives the checksum a received case must have.
find_package(DCMTK REQUIRED)

volfocus_add_test(InboxE2ETest e2e
  SOURCES InboxE2ETest.cpp
  LIBS volfocus::io DCMTK::dcmnet DCMTK::dcmdata)
target_include_directories(InboxE2ETest PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_compile_definitions(InboxE2ETest PRIVATE VOLFOCUS_INBOX_BINARY="$<TARGET_FILE:volfocus-inbox>"
  VOLFOCUS_IMPORT_BINARY="$<TARGET_FILE:volfocus-import>")
add_dependencies(InboxE2ETest volfocus-inbox volfocus-import)

# Orthanc (Debian's orthanc package) as the PACS, driven over its REST API with curl.
volfocus_add_test(OrthancE2ETest e2e
  SOURCES OrthancE2ETest.cpp
  LIBS volfocus::io)
target_include_directories(OrthancE2ETest PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_compile_definitions(OrthancE2ETest PRIVATE VOLFOCUS_INBOX_BINARY="$<TARGET_FILE:volfocus-inbox>"
  VOLFOCUS_IMPORT_BINARY="$<TARGET_FILE:volfocus-import>")
add_dependencies(OrthancE2ETest volfocus-inbox volfocus-import)

# The object checks alone, on real files that DCMTK edits (no network).
volfocus_add_test(ReceivedObjectTest pure
  SOURCES ReceivedObjectTest.cpp
  LIBS volfocus::inbox DCMTK::dcmdata)
target_include_directories(ReceivedObjectTest PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
