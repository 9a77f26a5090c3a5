# The explorer: paper Algorithm 1 as an object (perception -> planning -> control, coverage, P).
add_library(rb5_explorer explorer.cpp explored_grid.cpp)
add_library(rb5::explorer ALIAS rb5_explorer)
target_link_libraries(rb5_explorer PUBLIC rb5::common rb5::path rb5::planning rb5::control
  rb5::perception rb5::config PRIVATE rb5::options)
