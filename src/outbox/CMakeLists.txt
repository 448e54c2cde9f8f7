# src/outbox: the sender that takes what the kiosk and volfocus-render wrote
# into the outbox (io/Outbox.h) to the PACS (volfocus-outbox). May use
# src/io and src/core; the kiosk never links it: the two share the outbox
# folder on disk and nothing else, as the kiosk and the inbox share the case
# library.
find_package(DCMTK REQUIRED)

add_library(volfocus_outbox OutboxSender.cpp)
add_library(volfocus::outbox ALIAS volfocus_outbox)
target_link_libraries(volfocus_outbox PUBLIC volfocus::io volfocus::core PRIVATE DCMTK::dcmnet DCMTK::dcmdata
  volfocus_warnings)

add_executable(volfocus-outbox cli/OutboxMain.cpp)
target_link_libraries(volfocus-outbox PRIVATE volfocus::outbox DCMTK::oflog volfocus_warnings)

include(GNUInstallDirs)
install(TARGETS volfocus-outbox RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/systemd/volfocus-outbox.service DESTINATION lib/systemd/system)
