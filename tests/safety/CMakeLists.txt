# The footprint safety filter on hand-drawn obstacle sets and grids (labels core, sim, bench:
# the filter guards rb5 and the baselines in the simulator).
rb5_add_test(NAME test_safety LABEL core sim bench SOURCES footprint_safety_test.cpp
  LIBS rb5::safety rb5::config)
