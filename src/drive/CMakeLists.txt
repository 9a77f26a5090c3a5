# The host side of the motor-controller link: MotorLink (commands -> frames over a serial device,
# STATUS back, reconnection). The protocol itself is the firmware core's (rb5::motor_core).
add_library(rb5_drive STATIC motor_link.cpp wheel_command_conversion.cpp)
add_library(rb5::drive ALIAS rb5_drive)
target_link_libraries(rb5_drive PUBLIC rb5::common rb5::serial rb5::motor_core
  PRIVATE rb5::options spdlog::spdlog)
