# Placeholder: the explorer stage is built by its issue. Replace with the real library.
add_library(rb5_explorer INTERFACE)
add_library(rb5::explorer ALIAS rb5_explorer)
target_link_libraries(rb5_explorer INTERFACE rb5::common)
