# The ROS adapter's per-frame cost beside the core's: rb5_bench_ros (docs/ros.md).
add_executable(rb5_bench_ros bench_ros.cpp)
target_link_libraries(rb5_bench_ros PRIVATE rb5::ros rb5::perception rb5::options benchmark::benchmark)
