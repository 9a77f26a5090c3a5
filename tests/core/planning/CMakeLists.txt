# Path function, planning, control and explorer tests (label core).
rb5_add_test(NAME test_core_planning LABEL core
  SOURCES path_function_test.cpp guiding_vector_field_test.cpp candidate_planner_test.cpp
  LIBS rb5::path rb5::control rb5::planning)
rb5_add_test(NAME test_core_explorer LABEL core
  SOURCES explorer_test.cpp explored_grid_test.cpp LIBS rb5::explorer rb5::config rb5::perception)
rb5_add_test(NAME test_core_explorer_stale LABEL core safety
  SOURCES explorer_stale_test.cpp LIBS rb5::explorer rb5::config rb5::config_yaml)
rb5_add_test(NAME test_core_config LABEL core SOURCES config_test.cpp LIBS rb5::config rb5::config_yaml)
rb5_add_test(NAME test_core_explorer_alloc LABEL core SOURCES explorer_alloc_test.cpp
  LIBS rb5::explorer rb5::config rb5::allocation_counter)
