# Tests labelled 'radio'.
rb5_add_test(NAME rb5_radio_tests LABEL radio
  SOURCES airtime_test.cpp cmac_test.cpp key_file_test.cpp frame_test.cpp rn2903_reply_test.cpp
          rn2903_emulator_test.cpp teleop_state_machine_test.cpp tx_scheduler_test.cpp
          rn2903_driver_test.cpp link_end_to_end_test.cpp udp_link_test.cpp
          link_duty_cycle_test.cpp rn2903_clock_test.cpp half_duplex_turn_test.cpp
  LIBS rb5::radio)

# Fault injection of issue 9 (restarts, clocks, forgery, keys): also under the 'safety' label.
rb5_add_test(NAME rb5_radio_safety_tests LABEL radio safety
  SOURCES teleop_fault_test.cpp estop_latch_file_test.cpp key_file_fault_test.cpp
          udp_peer_test.cpp session_test.cpp counter_jump_test.cpp forgery_test.cpp
  LIBS rb5::radio)

# The `rb5 radio` commands, through the real program.
rb5_program_path(rb5_program rb5)
add_test(NAME radio_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/radio_cli_test.sh ${rb5_program})
set_tests_properties(radio_cli PROPERTIES LABELS radio TIMEOUT 60)

# The emulator program, started as a process.
rb5_add_test(NAME rb5_radio_emulator_program_test LABEL radio
  SOURCES emulator_program_test.cpp LIBS rb5::radio)
rb5_program_path(radio_emulator rb5-radio-emulator)
target_compile_definitions(rb5_radio_emulator_program_test PRIVATE
  RB5_RADIO_EMULATOR="${radio_emulator}")
add_dependencies(rb5_radio_emulator_program_test rb5-radio-emulator)

# Issue 9 fault injection: a FIFO as the key file.
rb5_add_test(NAME rb5_radio_key_input_test LABEL radio safety
  SOURCES key_file_input_test.cpp LIBS rb5::radio)
