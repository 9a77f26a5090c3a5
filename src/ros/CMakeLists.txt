# The ROS 1 adapter (issue 14, docs/ros.md): message conversions, ROS sensor/pose sources for the
# robot runtime, the explorer's outputs as messages, the rb5 node and the simulator node. Built
# only where ROS is found (RB5_ROS=AUTO), always (ON: an error without ROS) or never (OFF). ROS
# is used through pkg-config, without catkin (Debian 12's ROS 1 packages or ROS Noetic).
if(RB5_ROS STREQUAL "OFF")
  return()
endif()
find_package(PkgConfig REQUIRED)
set(rb5_ros_modules roscpp tf2_ros sensor_msgs nav_msgs geometry_msgs visualization_msgs
  diagnostic_msgs std_msgs std_srvs rosgraph_msgs)
if(RB5_ROS STREQUAL "ON")
  pkg_check_modules(RB5_ROS_DEPS REQUIRED IMPORTED_TARGET ${rb5_ros_modules})
else()
  pkg_check_modules(RB5_ROS_DEPS QUIET IMPORTED_TARGET ${rb5_ros_modules})
  if(NOT RB5_ROS_DEPS_FOUND)
    message(STATUS "rb5: ROS 1 not found (roscpp, tf2_ros, ...): the ROS adapter is not built")
    return()
  endif()
endif()
message(STATUS "rb5: building the ROS 1 adapter (roscpp ${RB5_ROS_DEPS_roscpp_VERSION})")
include(ros_cxx20_headers.cmake)
set(rb5_ros_cxx20_dir ${CMAKE_BINARY_DIR}/ros_cxx20/include)
rb5_ros_cxx20_headers(${rb5_ros_cxx20_dir} ${RB5_ROS_DEPS_INCLUDE_DIRS} /usr/include)
# Every ROS target links this: the C++20-clean message headers first, then ROS.
add_library(rb5_ros_deps INTERFACE)
add_library(rb5::ros_deps ALIAS rb5_ros_deps)
target_include_directories(rb5_ros_deps SYSTEM BEFORE INTERFACE ${rb5_ros_cxx20_dir})
target_link_libraries(rb5_ros_deps INTERFACE PkgConfig::RB5_ROS_DEPS)

add_library(rb5_ros STATIC
  depth_image_conversion.cpp
  point_cloud_conversion.cpp
  tf_conversion.cpp
  map_odom_jump.cpp
  explorer_messages.cpp
  problem_log.cpp
  rtabmap_info.cpp
  ros_sources.cpp
  ros_inputs.cpp
  ros_teleop.cpp
  ros_outputs.cpp
  node_params.cpp
  node_diagnostics.cpp
)
add_library(rb5::ros ALIAS rb5_ros)
target_link_libraries(rb5_ros PUBLIC rb5::robot rb5::explorer rb5::config rb5::ros_deps
  PRIVATE rb5::options nlohmann_json::nlohmann_json)

# `rb5 robot --ros` (src/robot/ros_robot_io.hpp): the robot program's ROS sources. Its source
# sits with the robot runtime; it is built here, where ROS is found, and src/cli links it when
# the target exists.
add_library(rb5_robot_ros STATIC ${CMAKE_SOURCE_DIR}/src/robot/ros_robot_io.cpp)
add_library(rb5::robot_ros ALIAS rb5_robot_ros)
target_link_libraries(rb5_robot_ros PUBLIC rb5::robot PRIVATE rb5::ros rb5::options)

add_executable(rb5_ros_node rb5_ros_node.cpp)
target_link_libraries(rb5_ros_node PRIVATE rb5::ros rb5::robot rb5::drive rb5::config_yaml rb5::options)

add_executable(rb5_sim_node rb5_sim_node.cpp)
target_link_libraries(rb5_sim_node PRIVATE rb5::ros rb5::sim rb5::config_yaml rb5::options nlohmann_json::nlohmann_json)

# The layout roslaunch looks in: lib/<package>/ for the nodes, share/<package>/ for the rest.
install(TARGETS rb5_ros_node rb5_sim_node RUNTIME DESTINATION lib/rb5)
install(FILES package.xml DESTINATION share/rb5)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/launch/ DESTINATION share/rb5/launch)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/rviz/ DESTINATION share/rb5/rviz)
