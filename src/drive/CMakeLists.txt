# Placeholder: the drive stage is built by its issue. Replace with the real library.
add_library(rb5_drive INTERFACE)
add_library(rb5::drive ALIAS rb5_drive)
target_link_libraries(rb5_drive INTERFACE rb5::common)
