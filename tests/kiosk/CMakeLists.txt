volfocus_add_test(UiTest pure
  SOURCES UiMachineTest.cpp DeviceReachabilityTest.cpp SceneTextTest.cpp
  LIBS volfocus::ui)
