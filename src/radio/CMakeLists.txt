# LoRa / Wi-Fi teleoperation link: airtime, authenticated frames, RN2903 driver and emulator,
# UDP transport, robot-side teleoperation state machine (docs/radio-protocol.md).
add_library(rb5_radio
  airtime.cpp
  base_link.cpp
  cmac.cpp
  emulated_radio_pair.cpp
  estop_latch_file.cpp
  forgery_guard.cpp
  frame.cpp
  frame_counter.cpp
  key_file.cpp
  messages.cpp
  radio_worker.cpp
  reliable_sender.cpp
  rn2903_driver.cpp
  rn2903_emulator.cpp
  rn2903_emulator_host.cpp
  rn2903_reply.cpp
  robot_link.cpp
  session.cpp
  simulated_channel.cpp
  teleop_state_machine.cpp
  tx_scheduler.cpp
  udp_transport.cpp
)
add_library(rb5::radio ALIAS rb5_radio)
target_link_libraries(rb5_radio PUBLIC rb5::common rb5::serial OpenSSL::Crypto
                                       Threads::Threads PRIVATE rb5::options rb5::file_bytes)

# Two emulated RN2903s behind pseudo-terminals, joined by a simulated channel.
add_executable(rb5-radio-emulator rb5_radio_emulator_main.cpp)
target_link_libraries(rb5-radio-emulator PRIVATE rb5::radio rb5::options CLI11::CLI11)
set_target_properties(rb5-radio-emulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
