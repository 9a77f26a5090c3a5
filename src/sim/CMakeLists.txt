# Placeholder: the sim stage is built by its issue. Replace with the real library.
add_library(rb5_sim INTERFACE)
add_library(rb5::sim ALIAS rb5_sim)
target_link_libraries(rb5_sim INTERFACE rb5::common)
