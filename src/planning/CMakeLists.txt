# Placeholder: the planning stage is built by its issue. Replace with the real library.
add_library(rb5_planning INTERFACE)
add_library(rb5::planning ALIAS rb5_planning)
target_link_libraries(rb5_planning INTERFACE rb5::common)
