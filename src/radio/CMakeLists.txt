# Placeholder: the radio stage is built by its issue. Replace with the real library.
add_library(rb5_radio INTERFACE)
add_library(rb5::radio ALIAS rb5_radio)
target_link_libraries(rb5_radio INTERFACE rb5::common)
