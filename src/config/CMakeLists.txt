# Placeholder: the config stage is built by its issue. Replace with the real library.
add_library(rb5_config INTERFACE)
add_library(rb5::config ALIAS rb5_config)
target_link_libraries(rb5_config INTERFACE rb5::common)
