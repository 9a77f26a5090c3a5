add_library(rb5_common INTERFACE)
add_library(rb5::common ALIAS rb5_common)
target_include_directories(rb5_common INTERFACE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(rb5_common INTERFACE Eigen3::Eigen)
