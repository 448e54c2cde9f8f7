# src/core: pure C++20 and GLM. No GL, SDL or DCMTK may be included here.
add_library(volfocus_core
  AtomicFile.cpp
  Attenuation.cpp
  AxisMapping.cpp
  Camera.cpp
  CtaPhantom.cpp
  EffectLut.cpp
  FocusContext.cpp
  FocusRegion.cpp
  Half.cpp
  Highlighting.cpp
  LutFile.cpp
  ReferenceRenderer.cpp
  TransferFunction.cpp
  Volume.cpp
)
add_library(volfocus::core ALIAS volfocus_core)
target_include_directories(volfocus_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(volfocus_core PUBLIC glm::glm PRIVATE volfocus_warnings)
