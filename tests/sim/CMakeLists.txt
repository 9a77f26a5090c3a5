# Tests labelled 'sim': worlds and map_server rules, the camera, the body, the pose source, the
# compute model, the scripted operator and a short end-to-end run.
rb5_add_test(NAME rb5_sim_tests LABEL sim
  SOURCES
    map_server_map_test.cpp
    map_server_conformance_test.cpp
    map_edge_test.cpp
    coverage_truth_test.cpp
    map_outside_test.cpp
    world_loader_test.cpp
    depth_camera_test.cpp
    depth_noise_test.cpp
    depth_geometry_test.cpp
    ray_samples_test.cpp
    collision_map_test.cpp
    skid_steer_robot_test.cpp
    pose_source_test.cpp
    compute_model_test.cpp
    scripted_operator_test.cpp
    simulation_test.cpp
  LIBS rb5::sim rb5::perception rb5::planning PNG::PNG nlohmann_json::nlohmann_json)

# Issue 9's bounded map images (own binary: it replaces operator new to watch allocations).
rb5_add_test(NAME rb5_sim_safety_tests LABEL sim safety
  SOURCES map_image_limits_test.cpp
  LIBS rb5::sim PNG::PNG)

# The issue's acceptance runs (whole explorations of the shipped worlds).
rb5_add_test(NAME rb5_acceptance_tests LABEL sim
  SOURCES acceptance_test.cpp
  LIBS rb5::sim rb5::perception rb5::planning)

# Issue 9 fault injection: world size and work bounds, FIFOs, camera size, checked writes.
rb5_add_test(NAME rb5_sim_input_tests LABEL sim safety
  SOURCES input_bounds_test.cpp LIBS rb5::sim rb5::perception)

# `rb5 explore`'s argument and output checks, through the real program.
add_test(NAME explore_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/explore_cli_test.sh $<TARGET_FILE:rb5>)
set_tests_properties(explore_cli PROPERTIES LABELS "sim;safety" TIMEOUT 120)
