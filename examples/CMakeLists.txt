# Small numbered programs showing the exploration core's API (build/examples/NN_name).
foreach(name 01_plan_one_frame 02_track_a_path 03_explorer_loop 04_config_yaml)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE rb5::options rb5::perception rb5::planning
    rb5::control rb5::explorer rb5::config rb5::config_yaml)
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name})
endforeach()
