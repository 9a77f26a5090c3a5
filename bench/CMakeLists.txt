# Google Benchmark programs (run by hand or by scripts/bench.sh, never as timed unit tests).
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(global)
if(TARGET rb5_ros)
  add_subdirectory(ros)
endif()
