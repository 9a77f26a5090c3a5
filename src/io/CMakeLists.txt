#Adapters at the edges : sensor - data files(depth PNG, RealSense intrinsics JSON, PCD) into the
#plain views perception reads.File errors name the file and the problem.
find_package(liblzf REQUIRED)
    add_library(rb5_io depth_png.cpp file_bytes.cpp pcd.cpp realsense_intrinsics.cpp)
        add_library(rb5::io ALIAS rb5_io)
            target_link_libraries(rb5_io PUBLIC rb5::common rb5::perception PRIVATE rb5::options
                                      PNG::PNG liblzf::liblzf nlohmann_json::nlohmann_json)
