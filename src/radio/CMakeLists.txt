# LoRa / Wi-Fi teleoperation link: airtime, authenticated frames, RN2903 driver and emulator,
# UDP transport, robot-side teleoperation state machine (docs/radio-protocol.md).
add_library(rb5_radio
  airtime.cpp
  cmac.cpp
  frame.cpp
  frame_counter.cpp
  key_file.cpp
  messages.cpp
)
add_library(rb5::radio ALIAS rb5_radio)
target_link_libraries(rb5_radio PUBLIC rb5::common OpenSSL::Crypto PRIVATE rb5::options)
