# Placeholder: the path stage is built by its issue. Replace with the real library.
add_library(rb5_path INTERFACE)
add_library(rb5::path ALIAS rb5_path)
target_link_libraries(rb5_path INTERFACE rb5::common)
