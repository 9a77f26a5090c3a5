# Path functions phi (paper Definition 1, Eq. 9): line, circle, cubic with value, gradient, Hessian.
add_library(rb5_path path_function.cpp path_factory.cpp path_sampling.cpp)
add_library(rb5::path ALIAS rb5_path)
target_link_libraries(rb5_path PUBLIC rb5::common PRIVATE rb5::options)
