# The global layer on hand-drawn grids (labels global and sim: `ctest -L sim` covers it).
rb5_add_test(NAME test_global LABEL global sim
  SOURCES frontier_map_test.cpp clearance_map_test.cpp travel_cost_field_test.cpp
    target_chooser_test.cpp failure_memory_test.cpp
  LIBS rb5::global rb5::config)
