# src/io: files and formats on disk (DICOM through DCMTK, PNG, the case
# library). May use src/core; never GL, SDL or input.
find_package(PNG REQUIRED)

add_library(volfocus_io
  Checksum.cpp
  Json.cpp
  PngImage.cpp
  SliceImage.cpp
)
add_library(volfocus::io ALIAS volfocus_io)
target_link_libraries(volfocus_io PUBLIC volfocus::core PRIVATE PNG::PNG volfocus_warnings)
