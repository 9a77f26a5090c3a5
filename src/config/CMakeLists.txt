# The aggregate configuration (every stage's parameters): plain structs, the key table with every
# key's range, and validation. No YAML here: the explorer links this.
add_library(rb5_config key_table.cpp)
add_library(rb5::config ALIAS rb5_config)
target_link_libraries(rb5_config PUBLIC rb5::common rb5::perception PRIVATE rb5::options)

# YAML loading and printing over the key table (yaml-cpp): for the CLI, the robot program, the
# simulator and tests.
add_library(rb5_config_yaml config_yaml.cpp)
add_library(rb5::config_yaml ALIAS rb5_config_yaml)
target_link_libraries(rb5_config_yaml PUBLIC rb5::config PRIVATE rb5::file_bytes yaml-cpp
  rb5::options)
