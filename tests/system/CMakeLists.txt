# Tests labelled 'system': `rb5 robot --sim` as a whole (issue 12): the runtime, the motor
# firmware core on a pty, the RN2903 emulator pair and the scripted person, on the simulation's
# clock. The fault tests also carry 'safety'.
rb5_add_test(NAME rb5_system_tests LABEL system
  SOURCES robot_sim_system_test.cpp LIBS rb5::robot_sim rb5::sim)
# The station's dead-end world (the browser scenario's take-over and hand-back).
target_compile_definitions(rb5_system_tests PRIVATE
  RB5_STATION_WORLDS="${PROJECT_SOURCE_DIR}/tests/station/worlds")
rb5_add_test(NAME rb5_system_fault_tests LABEL system safety
  SOURCES robot_sim_fault_test.cpp LIBS rb5::robot_sim)
# The short soak (10 simulated minutes, seeded random faults); scripts/soak.sh runs the 2-hour one.
rb5_add_test(NAME rb5_system_soak_test LABEL system safety soak
  SOURCES robot_sim_soak_test.cpp LIBS rb5::robot_sim)
# SIGTERM during `rb5 robot --sim`: exit 0, motors stopped first, files complete.
add_test(NAME robot_sim_sigterm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robot_sim_sigterm_test.sh
  $<TARGET_FILE:rb5>)
set_tests_properties(robot_sim_sigterm PROPERTIES LABELS "system;safety" TIMEOUT 60)
