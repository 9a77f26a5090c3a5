# Tests labelled 'bench': the baseline planners (explore_lite's frontier explorer, the authors'
# gap follower) on hand-drawn grids and point sets, and short runs of each in the simulator.
rb5_add_test(NAME rb5_baselines_tests LABEL bench
  SOURCES
    frontier/frontier_search_test.cpp
    frontier/grid_path_planner_test.cpp
    frontier/frontier_explorer_test.cpp
    gap/gap_finder_test.cpp
  LIBS rb5::baselines rb5::frontier rb5::gap)

rb5_add_test(NAME rb5_baseline_run_tests LABEL bench sim
  SOURCES baseline_run_test.cpp
  LIBS rb5::sim rb5::baselines)
