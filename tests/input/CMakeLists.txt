volfocus_add_test(InputTest pure
  SOURCES AxisResponseTest.cpp InputEventTest.cpp EvdevRecordingTest.cpp SpaceMouseTest.cpp SdlInputTest.cpp
  LIBS volfocus::input)
