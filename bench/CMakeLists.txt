# Benchmarks: speed against error, printed as markdown tables (bench/README.md).
add_executable(volfocus-bench-effect-lut EffectLutBench.cpp)
target_link_libraries(volfocus-bench-effect-lut PRIVATE volfocus::core volfocus_warnings)
add_subdirectory(render)

add_executable(volfocus-bench-import ImportBench.cpp)
find_package(DCMTK REQUIRED)
target_link_libraries(volfocus-bench-import PRIVATE volfocus::io DCMTK::dcmdata volfocus_warnings)
target_compile_definitions(volfocus-bench-import PRIVATE
  VOLFOCUS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  VOLFOCUS_IMPORT_BINARY="$<TARGET_FILE:volfocus-import>")
add_dependencies(volfocus-bench-import volfocus-import)
add_subdirectory(vtk)
