# Placeholder: the io stage is built by its issue. Replace with the real library.
add_library(rb5_io INTERFACE)
add_library(rb5::io ALIAS rb5_io)
target_link_libraries(rb5_io INTERFACE rb5::common)
