# Tests labelled 'ros': the ROS 1 adapter (src/ros). The unit suites need no ROS master; the
# graph tests start a real rosmaster on loopback (ros_graph_test.sh).
rb5_add_test(NAME rb5_ros_tests LABEL ros
  SOURCES depth_image_conversion_test.cpp point_cloud_conversion_test.cpp tf_conversion_test.cpp
    map_odom_jump_test.cpp explorer_messages_test.cpp rtabmap_info_test.cpp ros_teleop_test.cpp
  LIBS rb5::ros)

# The graph test: a real rosmaster on loopback, the simulator node, the rb5 node and a roscpp
# checker reading the topics; then rosbag record / play, and bad messages.
add_executable(rb5_ros_checker rb5_ros_checker.cpp)
target_link_libraries(rb5_ros_checker PRIVATE rb5::ros_deps rb5::options)
add_executable(rb5_ros_bad_input rb5_ros_bad_input.cpp)
target_link_libraries(rb5_ros_bad_input PRIVATE rb5::ros nlohmann_json::nlohmann_json rb5::options)
add_test(NAME ros_graph COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros_graph_test.sh $<TARGET_FILE:rb5>
  $<TARGET_FILE:rb5_ros_node> $<TARGET_FILE:rb5_sim_node> $<TARGET_FILE:rb5_ros_checker>
  $<TARGET_FILE:rb5_ros_bad_input> $<TARGET_FILE:rb5-motor-emulator>)
# Alone: its graphs run in lock-step (at most 4x real time), but rb5 robot --ros beside them,
# the bad-message phase and the time limit are on the wall clock.
# About 2 minutes on 2 busy cores (docs/ros.md); the timeout only guards against a hang.
set_tests_properties(ros_graph PROPERTIES LABELS "ros" TIMEOUT 360 RUN_SERIAL TRUE)
