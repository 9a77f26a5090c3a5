# Simulator benchmark (camera frames per second, allocations per frame): rb5_bench_sim.
add_executable(rb5_bench_sim bench_depth_camera.cpp)
target_link_libraries(rb5_bench_sim PRIVATE rb5::allocation_counter rb5::sim rb5::options benchmark::benchmark)
target_compile_definitions(rb5_bench_sim PRIVATE RB5_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Issue 11's planning step over a recorded run on mine_bruceton: rb5_bench_planning.
add_executable(rb5_bench_planning bench_planning_step.cpp)
target_link_libraries(rb5_bench_planning PRIVATE rb5::allocation_counter rb5::sim rb5::options
  benchmark::benchmark)
target_compile_definitions(rb5_bench_planning PRIVATE RB5_SHARED_DATA_DIR="${RB5_SHARED_DATA_DIR}")
if(RB5_BUILD_TESTS)
  # `ctest -L bench` runs it briefly (30 s of the run recorded): it records, replays and checks
  # that the replay gives the recorded commands; the figures come from a full run by hand.
  add_test(NAME rb5_bench_planning_brief COMMAND rb5_bench_planning)
  set_tests_properties(rb5_bench_planning_brief PROPERTIES LABELS bench
    ENVIRONMENT "RB5_BENCH_SIM_S=30" TIMEOUT 300)
endif()
