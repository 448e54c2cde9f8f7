# src/io: files and formats on disk (DICOM through DCMTK, PNG, the case
# library). May use src/core; never GL, SDL or input.
find_package(PNG REQUIRED)
find_package(DCMTK REQUIRED)
find_package(JPEG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENJPEG REQUIRED IMPORTED_TARGET libopenjp2)

add_library(volfocus_io
  CaseFile.cpp
  CaseLibrary.cpp
  Checksum.cpp
  DicomAttributes.cpp
  DicomCaseImport.cpp
  DicomCodecs.cpp
  DicomExport.cpp
  DicomImport.cpp
  DicomScan.cpp
  EncapsulatedFrames.cpp
  ImageSet.cpp
  Jpeg2000Frame.cpp
  JpegImage.cpp
  Json.cpp
  MappedFile.cpp
  MeasurementReport.cpp
  Outbox.cpp
  PngImage.cpp
  SecondaryCapture.cpp
  SliceImage.cpp
  SliceLayout.cpp
  SnapshotFile.cpp
  VolFile.cpp
)
add_library(volfocus::io ALIAS volfocus_io)
target_link_libraries(volfocus_io PUBLIC volfocus::core PRIVATE PNG::PNG JPEG::JPEG DCMTK::dcmdata DCMTK::dcmsr DCMTK::cmr DCMTK::dcmimgle DCMTK::dcmjpeg DCMTK::dcmjpls PkgConfig::OPENJPEG
  volfocus_warnings)

add_executable(volfocus-import cli/ImportMain.cpp)
target_link_libraries(volfocus-import PRIVATE volfocus::io volfocus_warnings)

add_executable(volfocus-cases cli/CasesMain.cpp)
target_link_libraries(volfocus-cases PRIVATE volfocus::io volfocus_warnings)

include(GNUInstallDirs)
install(TARGETS volfocus-import volfocus-cases RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
