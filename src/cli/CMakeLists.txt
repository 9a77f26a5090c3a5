add_executable(rb5 main.cpp demo_command.cpp explore_command.cpp drive_command.cpp radio_command.cpp
  bench_command.cpp robot_command.cpp station_command.cpp explore_station.cpp)
target_link_libraries(rb5 PRIVATE rb5::options rb5::common rb5::perception rb5::path rb5::planning
  rb5::control rb5::explorer rb5::config rb5::config_yaml rb5::io rb5::sim rb5::drive rb5::radio rb5::bench
  rb5::robot rb5::robot_sim rb5::robot_config rb5::station_sim CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
# `rb5 robot --ros` where the ROS adapter is built (src/ros): only robot_command.cpp sees it.
if(TARGET rb5_robot_ros)
  target_link_libraries(rb5 PRIVATE rb5::robot_ros)
  set_property(SOURCE robot_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS RB5_WITH_ROS=1)
endif()
# The program sits at the top of the build folder: build/rb5.
set_target_properties(rb5 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The station serves the page from the source tree and nipplejs from the build tree (npm ci).
# (On that file only, so that the other commands' objects do not change.)
set_source_files_properties(station_command.cpp explore_station.cpp PROPERTIES COMPILE_DEFINITIONS
  "RB5_STATION_WEB_DIR=\"${CMAKE_SOURCE_DIR}/web/station\";RB5_STATION_VENDOR_DIR=\"${CMAKE_BINARY_DIR}/web/node_modules\"")
