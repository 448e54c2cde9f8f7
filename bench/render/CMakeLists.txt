# The renderer's speed-against-error report (bench/render/README.md).
add_executable(volfocus-bench-render RenderBench.cpp ParetoPlot.cpp)
target_link_libraries(volfocus-bench-render PRIVATE volfocus::render volfocus_warnings)
