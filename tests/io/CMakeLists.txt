volfocus_add_test(IoTest pure
  SOURCES
    BodyMaskDicomTest.cpp
    CaseLibraryTest.cpp
    ChecksumTest.cpp
    DicomImportTest.cpp
    ImageSetTest.cpp
    ImportCliTest.cpp
    JsonTest.cpp
    PngImageTest.cpp
    SliceImageTest.cpp
    SliceLayoutTest.cpp
    SnapshotFileTest.cpp
    VolFileTest.cpp
  LIBS volfocus::io)

# The DICOM tests edit files and run the real importer binary.
find_package(DCMTK REQUIRED)
target_link_libraries(IoTest PRIVATE DCMTK::dcmdata)
target_compile_definitions(IoTest PRIVATE VOLFOCUS_IMPORT_EXE="$<TARGET_FILE:volfocus-import>"
  VOLFOCUS_CASES_EXE="$<TARGET_FILE:volfocus-cases>")
add_dependencies(IoTest volfocus-import volfocus-cases)
