# Benchmarks: speed against error, printed as markdown tables (bench/README.md).
add_executable(volfocus-bench-effect-lut EffectLutBench.cpp)
target_link_libraries(volfocus-bench-effect-lut PRIVATE volfocus::core volfocus_warnings)
add_subdirectory(render)
