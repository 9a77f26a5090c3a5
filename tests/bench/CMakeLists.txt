# Tests labelled 'bench': the sweep's plan and shards, results.csv and report.md, the metrics
# the bench reads (distance_to_90_m, interventions_per_hour), and `rb5 bench` end to end on two
# small worlds (determinism of a run, resume, shard + merge against a single bench).
rb5_add_test(NAME rb5_bench_tests LABEL bench
  SOURCES
    bench_plan_test.cpp
    bench_report_test.cpp
    run_metrics_test.cpp
    bench_runner_test.cpp
    bench_command_test.cpp
  LIBS rb5::bench rb5::sim nlohmann_json::nlohmann_json)
# The end-to-end tests run the rb5 program itself.
add_dependencies(rb5_bench_tests rb5)
target_compile_definitions(rb5_bench_tests PRIVATE RB5_PROGRAM="$<TARGET_FILE:rb5>")
