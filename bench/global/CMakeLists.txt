# Global-layer benchmark: frontier and clearance upkeep and the target choice, frame by frame, on
# the largest map of the shared data (mine_bruceton, 3350 m^2) revealed along a tour of it.
add_executable(rb5_bench_global bench_global.cpp)
target_link_libraries(rb5_bench_global PRIVATE rb5::global rb5::sim rb5::allocation_counter
  benchmark::benchmark rb5::options)
target_compile_definitions(rb5_bench_global PRIVATE RB5_SHARED_DATA_DIR="${RB5_SHARED_DATA_DIR}")
