# The explored region P on its own (the global layer reads it too, without the explorer).
add_library(rb5_explored_grid explored_grid.cpp)
add_library(rb5::explored_grid ALIAS rb5_explored_grid)
target_link_libraries(rb5_explored_grid PUBLIC rb5::common rb5::perception PRIVATE rb5::options)

# The explorer: paper Algorithm 1 as an object (perception -> planning -> control, coverage, P).
add_library(rb5_explorer explorer.cpp)
add_library(rb5::explorer ALIAS rb5_explorer)
target_link_libraries(rb5_explorer PUBLIC rb5::common rb5::path rb5::planning rb5::control
  rb5::perception rb5::config rb5::explored_grid PRIVATE rb5::options)
