# The global layer: frontier map, clearance map, travel costs and path, target choice, failure
# memory (plain data over the explored grid; no explorer dependency).
add_library(rb5_global global_config.cpp frontier_map.cpp clearance_map.cpp travel_cost_field.cpp
  failure_memory.cpp target_chooser.cpp global_layer.cpp)
add_library(rb5::global ALIAS rb5_global)
target_link_libraries(rb5_global PUBLIC rb5::common rb5::explored_grid PRIVATE rb5::config
  rb5::options)
