volfocus_add_test(IoTest pure
  SOURCES
    PngImageTest.cpp
  LIBS volfocus::io)
