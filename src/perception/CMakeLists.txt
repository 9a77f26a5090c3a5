# Stage 1, perception: depth image / xyz cloud -> Scan (obstacles, free space, V_t).
add_library(rb5_perception perception.cpp depth_to_cloud.cpp synthetic_scene.cpp)
add_library(rb5::perception ALIAS rb5_perception)
target_link_libraries(rb5_perception PUBLIC rb5::common PRIVATE rb5::options)
