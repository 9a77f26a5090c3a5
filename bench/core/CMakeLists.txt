# Exploration-core benchmark (perception, planning step, references).
# One program, rb5_bench_core: perception from a depth image and from an xyz cloud, a single read
# pass over the same data, one full explorer planning step and, when PCL is installed (optional,
# not in scripts/setup.sh: about 1.1 GB), PCL's VoxelGrid + EuclideanClusterExtraction.
add_executable(rb5_bench_core bench_core.cpp)
target_link_libraries(rb5_bench_core PRIVATE rb5::allocation_counter rb5::perception rb5::explorer rb5::config
  benchmark::benchmark rb5::options)
find_package(PCL 1.13 QUIET COMPONENTS common filters search kdtree segmentation)
if(PCL_FOUND)
  message(STATUS "rb5_bench_core: PCL ${PCL_VERSION} found, adding the PCL reference")
  target_sources(rb5_bench_core PRIVATE pcl_reference.cpp)
  target_include_directories(rb5_bench_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(rb5_bench_core PRIVATE RB5_HAVE_PCL ${PCL_DEFINITIONS})
  target_link_libraries(rb5_bench_core PRIVATE ${PCL_LIBRARIES})
else()
  message(STATUS "rb5_bench_core: PCL not found, the PCL reference is left out")
endif()
