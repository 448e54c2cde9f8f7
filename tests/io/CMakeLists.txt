volfocus_add_test(IoTest pure
  SOURCES
    PngImageTest.cpp
    SliceImageTest.cpp
  LIBS volfocus::io)
