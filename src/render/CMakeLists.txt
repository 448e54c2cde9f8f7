# src/render: OpenGL ES 3.0 through EGL. May use src/core only; never io, SDL
# or input. Its CLI (cli/) reads cases and writes PNGs through src/io.
find_package(PkgConfig REQUIRED)
pkg_check_modules(VOLFOCUS_EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(VOLFOCUS_GLES REQUIRED IMPORTED_TARGET glesv2)

# Every shaders/*.glsl is embedded as a string.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
file(GLOB VOLFOCUS_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(VOLFOCUS_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedShaders.cpp)
volfocus_embed_text(OUTPUT ${VOLFOCUS_SHADER_CPP} INPUTS ${VOLFOCUS_SHADER_FILES} FROM "shaders/*.glsl"
                    HEADER render/ShaderSources.h NAMESPACE volfocus::render TYPE ShaderSource ARRAY kShaders
                    FUNCTION embeddedShaders DELIMITER volfocus_glsl)

add_library(volfocus_render
  EglContext.cpp
  GlObjects.cpp
  ShaderProgram.cpp
  ShaderSources.cpp
  GpuVolume.cpp
  ProgressiveView.cpp
  VolumeRenderer.cpp
  SliceRenderer.cpp
  RenderTarget.cpp
  ViewMarkers.cpp
  ${VOLFOCUS_SHADER_CPP}
)
add_library(volfocus::render ALIAS volfocus_render)
target_include_directories(volfocus_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(volfocus_render
  PUBLIC volfocus::core PkgConfig::VOLFOCUS_EGL PkgConfig::VOLFOCUS_GLES
  PRIVATE volfocus_warnings)

add_executable(volfocus-render cli/RenderMain.cpp cli/ResultExport.cpp)
target_link_libraries(volfocus-render PRIVATE volfocus::render volfocus::io volfocus_warnings)
