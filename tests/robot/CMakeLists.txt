# Tests labelled 'robot': the robot runtime (src/robot) with simulated time.
rb5_add_test(NAME rb5_robot_tests LABEL robot
  SOURCES robot_runtime_test.cpp recorded_source_test.cpp robot_io_config_test.cpp
  LIBS rb5::robot rb5::robot_config)
