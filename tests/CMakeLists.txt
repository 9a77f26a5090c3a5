# One folder of GoogleTest suites per area; each registers its tests with a CTest label
# (`ctest -L core`, `-L sim`, `-L drive`, `-L radio`, `-L bench`).
add_subdirectory(core)
add_subdirectory(safety)
add_subdirectory(explorer)
add_subdirectory(sim)
add_subdirectory(baselines)
add_subdirectory(drive)
add_subdirectory(radio)
add_subdirectory(bench)
add_subdirectory(robot)
add_subdirectory(global)
