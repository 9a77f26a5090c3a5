# The exploration decision behind one interface: rb5's Explorer and the baselines run in the same
# simulator (explore_lite's frontier explorer, the authors' reactive gap follower).
add_library(rb5_baseline_common INTERFACE)
add_library(rb5::baseline_common ALIAS rb5_baseline_common)
target_link_libraries(rb5_baseline_common INTERFACE rb5::common rb5::explorer rb5::safety
  rb5::perception rb5::config)

add_library(rb5_frontier
  frontier/cost_grid.cpp
  frontier/frontier_search.cpp
  frontier/grid_path_planner.cpp
  frontier/frontier_explorer.cpp)
add_library(rb5::frontier ALIAS rb5_frontier)
target_link_libraries(rb5_frontier PUBLIC rb5::baseline_common rb5::control rb5::path
  PRIVATE rb5::options)

add_library(rb5_gap gap/gap_finder.cpp gap/gap_follower.cpp)
add_library(rb5::gap ALIAS rb5_gap)
target_link_libraries(rb5_gap PUBLIC rb5::baseline_common rb5::control rb5::path
  PRIVATE rb5::options)

add_library(rb5_baselines planner_factory.cpp)
add_library(rb5::baselines ALIAS rb5_baselines)
target_link_libraries(rb5_baselines PUBLIC rb5::baseline_common rb5::frontier rb5::gap
  rb5::explorer PRIVATE rb5::options)
