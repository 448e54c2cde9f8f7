volfocus_add_test(IoTest pure
  SOURCES
    ChecksumTest.cpp
    JsonTest.cpp
    PngImageTest.cpp
    SliceImageTest.cpp
  LIBS volfocus::io)
