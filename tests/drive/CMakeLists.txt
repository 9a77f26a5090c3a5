# Tests labelled 'drive': serial transport, motor protocol, firmware core, host link, emulator;
# the fault-injection suites (issue 9) also carry 'safety'.
rb5_add_test(NAME rb5_serial_test LABEL drive SOURCES serial_port_test.cpp LIBS rb5::serial)
rb5_add_test(NAME rb5_motor_core_test LABEL drive
  SOURCES protocol_test.cpp motor_controller_test.cpp LIBS rb5::motor_core)
rb5_add_test(NAME rb5_motor_safety_test LABEL drive safety
  SOURCES motor_safety_test.cpp LIBS rb5::motor_core)
rb5_add_test(NAME rb5_motor_link_test LABEL drive
  SOURCES motor_link_test.cpp wheel_command_conversion_test.cpp
  LIBS rb5::drive rb5::serial nlohmann_json::nlohmann_json)
rb5_add_test(NAME rb5_motor_link_safety_test LABEL drive safety
  SOURCES motor_link_safety_test.cpp
  LIBS rb5::drive rb5::serial rb5::motor_core nlohmann_json::nlohmann_json)
# MotorLink on a simulated clock against the firmware core behind a pty (issue 12).
rb5_add_test(NAME rb5_motor_link_clock_test LABEL drive
  SOURCES motor_link_clock_test.cpp LIBS rb5::drive rb5::serial rb5::motor_core)
# The link tests run the real emulator binary over a pseudo-terminal.
rb5_program_path(motor_emulator rb5-motor-emulator)
foreach(t rb5_motor_link_test rb5_motor_link_safety_test)
  add_dependencies(${t} rb5-motor-emulator)
  target_compile_definitions(${t} PRIVATE RB5_MOTOR_EMULATOR="${motor_emulator}")
endforeach()

# Issue 9 fault injection: --link never removes what it did not create; drive limits.
rb5_add_test(NAME rb5_pty_link_test LABEL drive safety
  SOURCES pseudo_terminal_link_test.cpp LIBS rb5::serial)
rb5_program_path(rb5_program rb5)
rb5_program_path(radio_emulator rb5-radio-emulator)
add_test(NAME drive_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/drive_cli_test.sh ${rb5_program}
  ${motor_emulator} ${radio_emulator})
set_tests_properties(drive_cli PROPERTIES LABELS "drive;safety" TIMEOUT 120)
