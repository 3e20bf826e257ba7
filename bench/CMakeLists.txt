find_package(benchmark REQUIRED)
add_executable(prism_bench spectrum_bench.cpp render_bench.cpp photon_bench.cpp texture_bench.cpp material_bench.cpp
  shape_bench.cpp)
target_link_libraries(prism_bench PRIVATE prism_core benchmark::benchmark_main)
target_compile_definitions(prism_bench PRIVATE PRISM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# sppm at scale: its own main (one JSON line per configuration), driven by scripts/scale-bench.
add_executable(prism_scale_bench scale_bench.cpp)
target_link_libraries(prism_scale_bench PRIVATE prism_core)
