# The robot-side runtime (issue 12): sensor/pose source seams, recorded-files sources, the event
# log and the one-loop RobotRuntime joining explorer, motor link and teleop link (docs/robot.md).
add_library(rb5_robot STATIC allocator_settings.cpp event_log.cpp map_report.cpp
  recorded_source.cpp robot_runtime.cpp)
add_library(rb5::robot ALIAS rb5_robot)
target_link_libraries(rb5_robot PUBLIC rb5::common rb5::explorer rb5::drive rb5::radio rb5::io
  nlohmann_json::nlohmann_json PRIVATE rb5::options rb5::file_bytes)

# The robot program's YAML (core keys + robot_io): separate so the runtime does not link yaml-cpp.
add_library(rb5_robot_config STATIC robot_io_config.cpp)
add_library(rb5::robot_config ALIAS rb5_robot_config)
target_link_libraries(rb5_robot_config PUBLIC rb5::config rb5::robot PRIVATE rb5::config_yaml rb5::options rb5::file_bytes
  yaml-cpp)

# `rb5 robot --sim`: the simulator as sensors, pose and body, the motor firmware core on a pty,
# the RN2903 emulator pair and the scripted person at the base station (docs/robot.md).
add_library(rb5_robot_sim STATIC emulated_teensy.cpp sim_base_station.cpp sim_robot_run.cpp
  sim_world.cpp)
add_library(rb5::robot_sim ALIAS rb5_robot_sim)
target_link_libraries(rb5_robot_sim PUBLIC rb5::robot rb5::sim rb5::motor_core rb5::serial
  PRIVATE rb5::options)
