# Placeholder: the serial transport is built by the motor-controller issue (its helper owns it).
add_library(rb5_serial INTERFACE)
add_library(rb5::serial ALIAS rb5_serial)
target_link_libraries(rb5_serial INTERFACE rb5::common)
