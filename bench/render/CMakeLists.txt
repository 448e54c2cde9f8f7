# The renderer's speed-against-error report (bench/render/README.md).
add_executable(volfocus-bench-render RenderBench.cpp ParetoPlot.cpp)
# SDL2_ttf sets the Pareto plot's text (the kiosk's dependency already).
find_package(SDL2 REQUIRED)
find_package(SDL2_ttf REQUIRED)
target_link_libraries(volfocus-bench-render PRIVATE volfocus::render volfocus::io SDL2::SDL2 SDL2_ttf::SDL2_ttf volfocus_warnings)
