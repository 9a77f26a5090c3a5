add_library(rb5_common INTERFACE)
add_library(rb5::common ALIAS rb5_common)
target_include_directories(rb5_common INTERFACE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(rb5_common INTERFACE Eigen3::Eigen)

# For test and benchmark programs only: replaces the global operator new/delete with counting
# ones (an OBJECT library, so that its definitions are always linked in).
add_library(rb5_allocation_counter OBJECT allocation_counter.cpp)
add_library(rb5::allocation_counter ALIAS rb5_allocation_counter)
target_link_libraries(rb5_allocation_counter PUBLIC rb5::common PRIVATE rb5::options)
