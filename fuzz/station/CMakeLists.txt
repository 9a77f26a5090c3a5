# The base station's request and message handling (docs/station.md): WebApp::respond and
# authorize_websocket on any request fields, WebApp::on_message / parse_client_message on any
# WebSocket text. The station's sources are compiled into the target (not linked from
# rb5::station) so that libFuzzer's coverage instrumentation reaches them.
set(RB5_STATION_DIR ${CMAKE_SOURCE_DIR}/src/station)
rb5_add_fuzzer(NAME fuzz_station_request SOURCES fuzz_station_request.cpp
  ${RB5_STATION_DIR}/client_message.cpp ${RB5_STATION_DIR}/password_hash.cpp
  ${RB5_STATION_DIR}/robot_map.cpp ${RB5_STATION_DIR}/robot_status.cpp
  ${RB5_STATION_DIR}/station.cpp
  ${RB5_STATION_DIR}/user_sessions.cpp ${RB5_STATION_DIR}/web_app.cpp
  ${CMAKE_SOURCE_DIR}/src/robot/event_log.cpp
  LIBS rb5::radio nlohmann_json::nlohmann_json OpenSSL::Crypto)
target_compile_definitions(fuzz_station_request PRIVATE RB5_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# scripts/test.sh runs build-fuzz/fuzz/fuzz_*: put the program there.
set_target_properties(fuzz_station_request PROPERTIES RUNTIME_OUTPUT_DIRECTORY
  ${CMAKE_BINARY_DIR}/fuzz)
