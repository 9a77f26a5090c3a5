# Adapters at the edges: sensor data files (depth PNG, RealSense intrinsics JSON, PCD) into the
# plain views perception reads. File errors name the file and the problem.
find_package(liblzf REQUIRED)

# Whole-file reading of regular files only (every file reader uses it: configuration, worlds,
# images, intrinsics, point clouds, key files); no dependencies beyond POSIX.
add_library(rb5_file_bytes file_bytes.cpp)
add_library(rb5::file_bytes ALIAS rb5_file_bytes)
target_link_libraries(rb5_file_bytes PUBLIC rb5::common PRIVATE rb5::options)

add_library(rb5_io depth_png.cpp pcd.cpp realsense_intrinsics.cpp)
add_library(rb5::io ALIAS rb5_io)
target_link_libraries(rb5_io PUBLIC rb5::common rb5::perception rb5::file_bytes
  PRIVATE rb5::options PNG::PNG liblzf::liblzf nlohmann_json::nlohmann_json)
