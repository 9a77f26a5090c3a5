# The explored region P (a map-frame grid), on its own: the safety filter reads it too.
add_library(rb5_explored_grid explored_grid.cpp unknown_pocket.cpp)
add_library(rb5::explored_grid ALIAS rb5_explored_grid)
target_link_libraries(rb5_explored_grid PUBLIC rb5::common rb5::perception PRIVATE rb5::options)

# The explorer: paper Algorithm 1 as an object (perception -> planning -> control, coverage, P),
# its behaviours (recover, travel, approach) and the frontier search.
add_library(rb5_explorer explorer.cpp frontier_search.cpp recover_behaviour.cpp
  travel_behaviour.cpp approach_behaviour.cpp)
add_library(rb5::explorer ALIAS rb5_explorer)
target_link_libraries(rb5_explorer PUBLIC rb5::common rb5::explored_grid rb5::safety rb5::path
  rb5::planning rb5::control rb5::perception rb5::config rb5::global PRIVATE rb5::options)
