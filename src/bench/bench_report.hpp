// What `rb5 bench` writes from the finished runs: results.csv (one row per run, every
// metrics.json key) and report.md (per map, rate and planner the medians over seeds, the ratios
// rb5 / frontier and rb5 / gap, the pictures). Plain data in, text out.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/bench_plan.hpp"

namespace rb5::bench {

/// A finished run: what was run and its metrics.json.
struct RunResult {
  BenchRun run;
  nlohmann::json metrics;
  /// CPU time (user + system) the run's process used [s]; NaN when unknown. With the simulated
  /// time it says how fast the simulator is, whatever else the computer is doing.
  double cpu_time_s = std::numeric_limits<double>::quiet_NaN();
};

/// True for a run the bench killed at its wall-clock limit (metrics end_reason "timed_out"):
/// it is listed and counted, but has no coverage, times or distances to take medians of.
bool timed_out(const RunResult& result);

/// The results.csv columns that depend on the computer's clocks, not on the run (the
/// determinism check leaves them out): the metrics' wall times and the run's CPU time.
const std::vector<std::string>& wall_clock_keys();

/// Orders results by world label, planner (rb5, frontier, gap), rate and seed.
void sort_results(std::vector<RunResult>& results);

/// One header line and one row per run: run (the folder), world_label, run_planner,
/// run_rate_hz, run_seed, run_max_time_s, run_config (what the bench asked for; run_config is the
/// config YAML's path, empty for the defaults), run_cpu_time_s (empty when
/// unknown), then every metrics.json key
/// (the union over the runs, alphabetical): numbers as JSON prints them, null as an empty field, an
/// array as its length (intervention_log, collision_log), strings quoted when they hold a comma or
/// a quote.
std::string results_csv(const std::vector<RunResult>& results);

/// Picture file names (relative to the bench folder) for one map at one rate.
std::string coverage_time_figure(const std::string& label, double rate_hz);
std::string coverage_distance_figure(const std::string& label, double rate_hz);

struct ReportOptions {
  std::string command;       ///< the command that made the report (printed in it)
  bool with_figures = true;  ///< link the per-map coverage pictures
};

/// report.md: per map and rate, one row per planner with the medians over seeds of coverage,
/// T90, T99, distance to 90 %, collisions, interventions per hour, planning ms mean and max
/// (a time or distance to a level counts as not reached when the run did not reach it; its
/// median is "not reached" when half the seeds or more did not); then the ratios of the medians
/// rb5 / frontier and rb5 / gap for distance and time to 90 %; the pictures; the runs.
std::string report_md(const std::vector<RunResult>& results, const ReportOptions& options);

/// The median (mean of the two middle values for an even count); infinity counts as larger than
/// every number. NaN for an empty list.
double median(std::vector<double> values);

}  // namespace rb5::bench
