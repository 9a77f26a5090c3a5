# LoRa link fuzz targets: the frame decoder and the RN2903 reply parser. The parsers' sources are
# compiled into each target (not linked from rb5::radio) so that libFuzzer's coverage
# instrumentation reaches them.
set(RB5_RADIO_DIR ${CMAKE_SOURCE_DIR}/src/radio)
rb5_add_fuzzer(NAME fuzz_radio_frame SOURCES fuzz_radio_frame.cpp
  ${RB5_RADIO_DIR}/frame.cpp ${RB5_RADIO_DIR}/frame_counter.cpp ${RB5_RADIO_DIR}/messages.cpp
  ${RB5_RADIO_DIR}/cmac.cpp ${RB5_RADIO_DIR}/session.cpp
  LIBS rb5::common OpenSSL::Crypto)
rb5_add_fuzzer(NAME fuzz_rn2903_reply SOURCES fuzz_rn2903_reply.cpp ${RB5_RADIO_DIR}/rn2903_reply.cpp
  LIBS rb5::common)
# scripts/test.sh runs build-fuzz/fuzz/fuzz_*: put the programs there, not in fuzz/radio/.
set_target_properties(fuzz_radio_frame fuzz_rn2903_reply PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
