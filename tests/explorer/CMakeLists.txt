# The explorer's units alone: behaviours (recover, approach, travel) and the frontier search on
# hand-drawn grids (labels core, sim).
rb5_add_test(NAME test_explorer_units LABEL core sim
  SOURCES behaviour_test.cpp frontier_search_test.cpp watchdog_test.cpp unknown_pocket_test.cpp LIBS rb5::explorer rb5::config rb5::control)
