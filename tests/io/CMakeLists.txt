volfocus_add_test(IoTest pure
  SOURCES
    CaseLibraryTest.cpp
    ChecksumTest.cpp
    DicomImportTest.cpp
    ImageSetTest.cpp
    ImportCliTest.cpp
    Jpeg2000ImportTest.cpp
    ParallelImportTest.cpp
    JsonTest.cpp
    PngImageTest.cpp
    SliceImageTest.cpp
    SliceLayoutTest.cpp
    SnapshotFileTest.cpp
    VolFileTest.cpp
  PER_VOXEL_SOURCES BodyMaskDicomTest.cpp
  LIBS volfocus::io)

# The DICOM tests edit files and run the real importer binary.
find_package(DCMTK REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OPENJPEG REQUIRED IMPORTED_TARGET libopenjp2)
# The JPEG 2000 tests encode their series with OpenJPEG.
target_link_libraries(IoTest PRIVATE DCMTK::dcmdata PkgConfig::OPENJPEG)
target_compile_definitions(IoTest PRIVATE VOLFOCUS_IMPORT_EXE="$<TARGET_FILE:volfocus-import>"
  VOLFOCUS_CASES_EXE="$<TARGET_FILE:volfocus-cases>")
add_dependencies(IoTest volfocus-import volfocus-cases)

# What goes back to the PACS (issue 27): the secondary capture and the
# measurement report, checked with dicom3tools' dciodvfy and DCMTK's dsrdump.
volfocus_add_test(DicomResultsTest pure
  SOURCES DicomResultsTest.cpp
  LIBS volfocus::io DCMTK::dcmdata)
target_compile_definitions(DicomResultsTest PRIVATE VOLFOCUS_IMPORT_EXE="$<TARGET_FILE:volfocus-import>")
