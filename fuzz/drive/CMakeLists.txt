# Motor-controller link fuzz targets. The core's sources are compiled into the target (not
# linked from rb5::motor_core) so that libFuzzer's coverage instrumentation reaches the parser.
set(RB5_MOTOR_CORE_DIR ${CMAKE_SOURCE_DIR}/firmware/teensy)
rb5_add_fuzzer(NAME fuzz_motor_frame SOURCES fuzz_motor_frame.cpp
  ${RB5_MOTOR_CORE_DIR}/core/cobs.cpp ${RB5_MOTOR_CORE_DIR}/core/protocol.cpp
  ${RB5_MOTOR_CORE_DIR}/core/frame_parser.cpp ${RB5_MOTOR_CORE_DIR}/core/motor_mixer.cpp
  ${RB5_MOTOR_CORE_DIR}/core/motor_controller.cpp)
target_include_directories(fuzz_motor_frame PRIVATE ${RB5_MOTOR_CORE_DIR})
set_target_properties(fuzz_motor_frame PROPERTIES CXX_STANDARD 17)
# scripts/test.sh runs build-fuzz/fuzz/fuzz_*: put the program there, not in fuzz/drive/.
set_target_properties(fuzz_motor_frame PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
