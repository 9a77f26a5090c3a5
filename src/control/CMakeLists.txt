# Placeholder: the control stage is built by its issue. Replace with the real library.
add_library(rb5_control INTERFACE)
add_library(rb5::control ALIAS rb5_control)
target_link_libraries(rb5_control INTERFACE rb5::common)
