# Render tests: real OpenGL ES 3 through EGL surfaceless (label gl), and the
# GLSL ES validation of every embedded shader variant with glslangValidator.
find_program(VOLFOCUS_GLSLANG glslangValidator REQUIRED)

volfocus_add_test(RenderGLTest gl
  SOURCES
    EglContextGLTest.cpp
    VolumeRendererGLTest.cpp
    FetchCountGLTest.cpp
    SliceRendererGLTest.cpp
    ProgressiveViewGLTest.cpp
    TiltedPhantomGLTest.cpp
    PickGLTest.cpp
    ViewMarkersGLTest.cpp
    RenderTestSupport.cpp
  LIBS volfocus::render volfocus::io)

volfocus_add_test(ShaderValidationTest pure
  SOURCES ShaderValidationTest.cpp
  LIBS volfocus::render)
target_compile_definitions(ShaderValidationTest PRIVATE VOLFOCUS_GLSLANG="${VOLFOCUS_GLSLANG}")

volfocus_add_test(RenderCliGLTest gl
  SOURCES RenderCliGLTest.cpp RenderTestSupport.cpp
  LIBS volfocus::render volfocus::io)
target_compile_definitions(RenderCliGLTest PRIVATE VOLFOCUS_RENDER_CLI="$<TARGET_FILE:volfocus-render>")
add_dependencies(RenderCliGLTest volfocus-render)

volfocus_add_test(RayJitterTest pure
  SOURCES RayJitterTest.cpp
  LIBS volfocus::core)

volfocus_add_test(EglDeviceGLTest gl
  SOURCES EglDeviceGLTest.cpp RenderTestSupport.cpp
  LIBS volfocus::render volfocus::io)
target_compile_definitions(EglDeviceGLTest PRIVATE VOLFOCUS_RENDER_CLI="$<TARGET_FILE:volfocus-render>")
add_dependencies(EglDeviceGLTest volfocus-render)

volfocus_add_test(MeasureCliGLTest gl
  SOURCES MeasureCliGLTest.cpp PickCliGLTest.cpp RenderTestSupport.cpp
  LIBS volfocus::render volfocus::io
  COST 30)
target_compile_definitions(MeasureCliGLTest PRIVATE VOLFOCUS_RENDER_CLI="$<TARGET_FILE:volfocus-render>")
add_dependencies(MeasureCliGLTest volfocus-render)

# --export-dicom (issue 27) on a case the real importer made of phantom-tilt.
volfocus_add_test(ExportDicomCliGLTest gl
  SOURCES ExportDicomCliGLTest.cpp RenderTestSupport.cpp
  LIBS volfocus::render volfocus::io
  COST 10)
target_compile_definitions(ExportDicomCliGLTest PRIVATE VOLFOCUS_RENDER_CLI="$<TARGET_FILE:volfocus-render>"
  VOLFOCUS_IMPORT_EXE="$<TARGET_FILE:volfocus-import>")
add_dependencies(ExportDicomCliGLTest volfocus-render volfocus-import)

# RenderTestSupport.cpp's outputDirectory().
foreach(suite RenderGLTest RenderCliGLTest EglDeviceGLTest MeasureCliGLTest ExportDicomCliGLTest)
  target_compile_definitions(${suite} PRIVATE
    VOLFOCUS_RENDER_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/render-test-output")
endforeach()
