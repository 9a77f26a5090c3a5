# Tests labelled 'station' (docs/station.md): the core, the web server over real UDP links, and
# the page in headless Chromium (also labelled 'browser').
rb5_add_test(NAME rb5_station_tests LABEL station
  SOURCES station_unit_test.cpp station_server_test.cpp station_lora_test.cpp station_tls_test.cpp
  station_map_test.cpp station_flood_test.cpp
  LIBS rb5::station_server)
target_compile_definitions(rb5_station_tests PRIVATE
  RB5_STATION_VENDOR_DIR="${CMAKE_BINARY_DIR}/web/node_modules")

# `rb5 robot --sim` against the station over UDP, in one process on the simulated clock.
rb5_add_test(NAME rb5_station_robot_sim_test LABEL station
  SOURCES station_robot_sim_test.cpp LIBS rb5::station_sim)
target_compile_definitions(rb5_station_robot_sim_test PRIVATE
  RB5_STATION_VENDOR_DIR="${CMAKE_BINARY_DIR}/web/node_modules")

# The page in headless Chromium (playwright-core from web/package.json, npm ci at build time).
find_program(RB5_NODE node)
if(RB5_NODE)
  rb5_add_test(NAME rb5_station_browser_test LABEL station browser
    SOURCES browser_test.cpp LIBS rb5::station_sim)
  target_compile_definitions(rb5_station_browser_test PRIVATE
    RB5_STATION_VENDOR_DIR="${CMAKE_BINARY_DIR}/web/node_modules"
    RB5_NODE="${RB5_NODE}" RB5_NODE_MODULES="${CMAKE_BINARY_DIR}/web/node_modules"
    RB5_PLAYWRIGHT="${CMAKE_BINARY_DIR}/web/node_modules/playwright-core/package.json"
    RB5_CHROMIUM="/usr/bin/chromium"
    RB5_SCREENSHOT_DIR="${CMAKE_BINARY_DIR}/station-screenshots")
  if(TARGET rb5_station_web)
    add_dependencies(rb5_station_browser_test rb5_station_web)
  endif()
endif()
# The TLS test's Beast client: the same GCC 12 false positive inside Asio as web_server.cpp.
set_source_files_properties(station_tls_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

# `rb5 explore --station` through the real program, for a few seconds of real time.
add_test(NAME explore_station_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/explore_station_cli_test.sh
  $<TARGET_FILE:rb5> ${CMAKE_CURRENT_SOURCE_DIR}/worlds/slot-dead-end.yaml)
set_tests_properties(explore_station_cli PROPERTIES LABELS station TIMEOUT 90)
