# Placeholder: the perception stage is built by its issue. Replace with the real library.
add_library(rb5_perception INTERFACE)
add_library(rb5::perception ALIAS rb5_perception)
target_link_libraries(rb5_perception INTERFACE rb5::common)
