# `rb5 bench`: the sweep (plan, shards), running it as `rb5 explore` subprocesses, results.csv,
# report.md and the coverage pictures. See docs/bench.md.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(rb5_bench
  bench_plan.cpp
  bench_report.cpp
  coverage_plot.cpp
  bench_folder.cpp
  bench_runner.cpp
)
add_library(rb5::bench ALIAS rb5_bench)
target_link_libraries(rb5_bench
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE rb5::options rb5::sim PkgConfig::CAIRO)
