# Simulator benchmark (camera frames per second, allocations per frame): rb5_bench_sim.
add_executable(rb5_bench_sim bench_depth_camera.cpp)
target_link_libraries(rb5_bench_sim PRIVATE rb5::allocation_counter rb5::sim rb5::options benchmark::benchmark)
target_compile_definitions(rb5_bench_sim PRIVATE RB5_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
