# The Teensy 4.0 motor firmware: a portable core (C++17, no exceptions, no heap, no Arduino) that
# the host reuses for the protocol, its emulator, and the Cortex-M7 cross build.

# The core built for the host: the protocol for src/drive, the logic for the emulator and tests.
add_library(rb5_motor_core STATIC
  core/cobs.cpp core/protocol.cpp core/frame_parser.cpp core/motor_mixer.cpp
  core/motor_controller.cpp)
add_library(rb5::motor_core ALIAS rb5_motor_core)
target_include_directories(rb5_motor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Keep the core within what the firmware toolchain gets (C++17, no exceptions).
set_target_properties(rb5_motor_core PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_options(rb5_motor_core PRIVATE -fno-exceptions)
target_link_libraries(rb5_motor_core PRIVATE rb5::options)

# The board on the host behind a pseudo-terminal (JSON events on stdout).
add_executable(rb5-motor-emulator emulator/motor_emulator_main.cpp)
target_link_libraries(rb5-motor-emulator PRIVATE rb5::motor_core rb5::serial rb5::options
  CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(rb5-motor-emulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Cortex-M7 cross build (scripts/build-firmware.sh) as part of the normal build.
if(RB5_BUILD_FIRMWARE)
  find_program(RB5_ARM_GXX arm-none-eabi-g++)
  if(RB5_ARM_GXX)
    add_custom_target(rb5_firmware ALL
      COMMAND ${CMAKE_SOURCE_DIR}/scripts/build-firmware.sh ${CMAKE_BINARY_DIR}/firmware
      COMMENT "Cross-compiling the motor firmware core for the Teensy 4.0 (Cortex-M7)"
      VERBATIM)
  else()
    message(STATUS "arm-none-eabi-g++ not found: the firmware cross build is skipped")
  endif()
endif()
