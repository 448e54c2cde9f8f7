# src/core: pure C++20 and GLM. No GL, SDL or DCMTK may be included here.

# Every presets/*.preset is embedded as a string, in file name order.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
file(GLOB VOLFOCUS_PRESET_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/presets/*.preset)
list(SORT VOLFOCUS_PRESET_FILES)
set(VOLFOCUS_PRESET_CPP ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedPresets.cpp)
volfocus_embed_text(OUTPUT ${VOLFOCUS_PRESET_CPP} INPUTS ${VOLFOCUS_PRESET_FILES} FROM "src/core/presets/*.preset"
                    HEADER core/RenderPreset.h NAMESPACE volfocus TYPE PresetSource ARRAY kPresets
                    FUNCTION embeddedPresetSources DELIMITER volfocus_preset)

add_library(volfocus_core
  AtomicFile.cpp
  BurnedInText.cpp
  Attenuation.cpp
  AxisMapping.cpp
  BodyMask.cpp
  Camera.cpp
  CaseDefaults.cpp
  CommandLine.cpp
  ServiceProcess.cpp
  CropBox.cpp
  CtaPhantom.cpp
  DisplayedBlockGrid.cpp
  DisplayedPoint.cpp
  DomeNeckRatio.cpp
  EffectLut.cpp
  EmptySpaceMap.cpp
  FocusContext.cpp
  FocusRegion.cpp
  Image.cpp
  Half.cpp
  Highlighting.cpp
  HugePages.cpp
  LutFile.cpp
  ParallelFor.cpp
  ParseNumber.cpp
  TextWords.cpp
  InteractionLevel.cpp
  RayModel.cpp
  RefinementBands.cpp
  ReferenceRenderer.cpp
  RenderPreset.cpp
  SceneSetup.cpp
  Shading.cpp
  SliceScreen.cpp
  TransferFunction.cpp
  Volume.cpp
  VolumePick.cpp
  ${VOLFOCUS_PRESET_CPP}
)
add_library(volfocus::core ALIAS volfocus_core)
target_include_directories(volfocus_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(volfocus_core PUBLIC glm::glm Threads::Threads PRIVATE volfocus_warnings)
# GCC's -O2 vectorizes only loops whose trip count needs no epilogue; the
# value-range scan of Volume.cpp is 25x faster with the full cost model.
# Integer and exact code only: float reductions are never reordered.
target_compile_options(volfocus_core PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>)
