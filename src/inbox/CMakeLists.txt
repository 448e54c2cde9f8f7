# src/inbox: the DICOM storage receiver a PACS pushes to (volfocus-inbox).
# May use src/io and src/core; the kiosk never links it (DESIGN.md: the two
# processes share the case library on disk and nothing else).
find_package(DCMTK REQUIRED)

add_library(volfocus_inbox
  InboxLog.cpp
  InboxServer.cpp
  ReceivedObject.cpp
  SeriesImport.cpp
  Spool.cpp
  StorageProvider.cpp
)
add_library(volfocus::inbox ALIAS volfocus_inbox)
target_link_libraries(volfocus_inbox PUBLIC volfocus::io volfocus::core DCMTK::dcmnet DCMTK::dcmdata
  PRIVATE volfocus_warnings)

add_executable(volfocus-inbox cli/InboxMain.cpp)
target_link_libraries(volfocus-inbox PRIVATE volfocus::inbox volfocus_warnings)

include(GNUInstallDirs)
install(TARGETS volfocus-inbox RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The service; its user and the library's shared group are in
# systemd/volfocus.sysusers.conf, installed with the kiosk's files.
install(FILES ${PROJECT_SOURCE_DIR}/systemd/volfocus-inbox.service DESTINATION lib/systemd/system)
