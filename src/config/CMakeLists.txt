# The aggregate configuration (every stage's parameters) with YAML loading and validation.
add_library(rb5_config config.cpp)
add_library(rb5::config ALIAS rb5_config)
target_link_libraries(rb5_config PUBLIC rb5::common rb5::perception PRIVATE rb5::planning
  rb5::control rb5::global rb5::file_bytes yaml-cpp rb5::options)
