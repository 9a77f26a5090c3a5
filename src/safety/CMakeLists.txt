# The footprint safety filter (command + obstacles + unknown cells -> safe command), shared by the
# explorer and the baselines.
add_library(rb5_safety footprint_safety.cpp)
add_library(rb5::safety ALIAS rb5_safety)
target_link_libraries(rb5_safety PUBLIC rb5::common rb5::explored_grid rb5::perception
  PRIVATE rb5::options)
