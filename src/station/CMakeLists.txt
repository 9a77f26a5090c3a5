# The base station (issue 13, docs/station.md): the core (links, robot status, rights, log), the
# radio adapter, the web side without sockets, and the Beast server (one file: it compiles slowly).
add_library(rb5_station STATIC
  client_message.cpp
  password_hash.cpp
  radio_loop.cpp
  robot_map.cpp
  robot_status.cpp
  station.cpp
  station_config.cpp
  user_sessions.cpp
  web_app.cpp
)
add_library(rb5::station ALIAS rb5_station)
target_link_libraries(rb5_station PUBLIC rb5::radio rb5::robot nlohmann_json::nlohmann_json
  OpenSSL::Crypto PRIVATE rb5::options yaml-cpp)

add_library(rb5_station_server STATIC web_server.cpp station_process.cpp)
add_library(rb5::station_server ALIAS rb5_station_server)
target_link_libraries(rb5_station_server PUBLIC rb5::station Boost::headers OpenSSL::SSL Threads::Threads
  PRIVATE rb5::options)
# GCC 12 reports -Wnull-dereference inside Asio's scheduler when inlined here (a false positive in
# Boost 1.74's headers, not in this code).
# The simulated robot and the station in one process (`rb5 explore --station`, the tests).
add_library(rb5_station_sim STATIC sim_station_run.cpp)
add_library(rb5::station_sim ALIAS rb5_station_sim)
target_link_libraries(rb5_station_sim PUBLIC rb5::station_server rb5::robot_sim PRIVATE rb5::options)
set_source_files_properties(web_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
