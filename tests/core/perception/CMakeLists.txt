# Perception and sensor-data loader tests (label core).
find_package(liblzf REQUIRED)  # to build binary_compressed PCD test data
rb5_add_test(NAME rb5_perception_tests LABEL core
  SOURCES perception_config_test.cpp perception_scene_test.cpp perception_input_test.cpp
          perception_real_data_test.cpp io_test.cpp
  LIBS rb5::perception rb5::io PNG::PNG liblzf::liblzf)
# Its own program: it replaces the global operator new to count allocations.
rb5_add_test(NAME rb5_perception_alloc_tests LABEL core
  SOURCES perception_alloc_test.cpp
  LIBS rb5::perception rb5::allocation_counter)
# Issue 9 fault injection: file readers and sizes bounded before they are trusted.
find_package(ZLIB REQUIRED)
rb5_add_test(NAME rb5_core_input_bounds_tests LABEL core safety
  SOURCES input_bounds_test.cpp LIBS rb5::io rb5::config rb5::config_yaml PNG::PNG ZLIB::ZLIB)
