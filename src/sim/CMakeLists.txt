# The simulator: worlds (map_server maps and rb5 worlds), the D435-like depth camera, skid-steer
# robot with collisions, SLAM-like pose source, compute-time model, scripted operator, coverage
# truth, and the exploration run with its metrics and pictures.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(rb5_sim
  height_grid.cpp
  map_image.cpp
  map_server_map.cpp
  map_outside.cpp
  collision_map.cpp
  reachable_space.cpp
  world_loader.cpp
  depth_camera.cpp
  depth_noise.cpp
  depth_geometry.cpp
  cpu_features.cpp
  skid_steer_robot.cpp
  pose_source.cpp
  compute_model.cpp
  coverage_tracker.cpp
  ray_samples.cpp
  scripted_operator.cpp
  sim_setup.cpp
  simulation.cpp
  run_report.cpp
  exploration_figure.cpp
  world_paths.cpp
)
add_library(rb5::sim ALIAS rb5_sim)
target_link_libraries(rb5_sim
  PUBLIC rb5::common rb5::perception rb5::explorer rb5::baselines rb5::config rb5::control rb5::path
  PRIVATE rb5::options rb5::file_bytes yaml-cpp PNG::PNG PkgConfig::CAIRO nlohmann_json::nlohmann_json)
target_compile_definitions(rb5_sim PRIVATE RB5_WORLDS_SOURCE_DIR="${CMAKE_SOURCE_DIR}/worlds")
# The coverage truth's per-sample loop computes both roundings and selects one; without trapping
# math GCC may do so branch-free (vectorised). The values are the same IEEE results.
set_source_files_properties(ray_samples.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
