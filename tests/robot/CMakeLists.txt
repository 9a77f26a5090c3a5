# Tests labelled 'robot': the robot runtime (src/robot) with simulated time.
rb5_add_test(NAME rb5_robot_tests LABEL robot
  SOURCES robot_runtime_test.cpp recorded_source_test.cpp robot_io_config_test.cpp
    robot_runtime_local_teleop_test.cpp
  LIBS rb5::robot rb5::robot_config)

# `rb5 robot` through the real program, against the emulated motor controller.
add_test(NAME robot_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robot_cli_test.sh $<TARGET_FILE:rb5>
  $<TARGET_FILE:rb5-motor-emulator> ${RB5_SHARED_DATA_DIR})
set_tests_properties(robot_cli PROPERTIES LABELS "robot;safety" TIMEOUT 60)
