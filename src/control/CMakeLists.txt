# Guiding vector field (Eq. 4) and the tracking controller (Algorithm 1 Line 14).
add_library(rb5_control guiding_vector_field.cpp path_controller.cpp)
add_library(rb5::control ALIAS rb5_control)
target_link_libraries(rb5_control PUBLIC rb5::common rb5::path PRIVATE rb5::options)
