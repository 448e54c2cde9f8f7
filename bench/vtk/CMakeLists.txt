# Our side of the comparison with VTK 9 (bench/vtk/README.md).
add_executable(volfocus-bench-vtk-scene VtkScene.cpp)
target_link_libraries(volfocus-bench-vtk-scene PRIVATE volfocus::render volfocus::io volfocus_warnings)
