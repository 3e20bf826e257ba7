find_package(benchmark REQUIRED)
add_executable(prism_bench spectrum_bench.cpp)
target_link_libraries(prism_bench PRIVATE prism_core benchmark::benchmark_main)
