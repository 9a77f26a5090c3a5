// The bench folder on disk (the file adapter around bench_plan / bench_report): which worlds a
// --worlds argument names, the run folders (<out>/<run_folder_name>/ with run.json, the run's
// metrics.json, trajectory.csv and pictures), reading them back, and writing results.csv,
// report.md and figures/.
#pragma once

#include <string>
#include <vector>

#include "bench/bench_plan.hpp"
#include "bench/bench_report.hpp"
#include "bench/coverage_plot.hpp"

namespace rb5::bench {

/// The worlds named by --worlds arguments: a folder gives every *.yaml under it (recursively,
/// sorted by path); a file or a shipped world's name gives itself. Labels: the folder's name for
/// a map.yaml or the only YAML of its folder, else the file's stem; a clash is told apart by
/// prefixing the folder's name. Paths are absolute. Throws std::runtime_error naming an argument
/// that is neither, or a folder without YAML files.
std::vector<BenchWorld> find_worlds(const std::vector<std::string>& args);

/// run.json: what a run folder holds (world label and path, planner, rate, seed, max time, the
/// config YAML's path ("" for none); the runner adds cpu_time_s, which run_from_json ignores).
nlohmann::json run_json(const BenchRun& run);
/// Throws std::runtime_error naming `where` when a key is missing or has the wrong type.
BenchRun run_from_json(const nlohmann::json& j, const std::string& where);

/// True when <out_dir>/<run folder> holds the finished run (run.json equal to `run`'s, and
/// metrics.json).
bool run_finished(const std::string& out_dir, const BenchRun& run);

/// The metrics.json the bench writes for a run it killed at the wall-clock limit: end_reason
/// "timed_out", timed_out true, wall_time_s, timeout_s, planner and world (nothing else is known).
nlohmann::json timed_out_metrics(const BenchRun& run, double wall_s, double timeout_s);

/// The wall-clock limit [s] a finished run in <out_dir> was killed at, 0 when it was not
/// (or is not there).
double recorded_timeout_s(const std::string& out_dir, const BenchRun& run);

/// Every finished run folder directly under `dir` (unfinished ones, *.partial, are skipped).
/// Throws std::runtime_error naming a run.json or metrics.json that does not parse.
std::vector<RunResult> load_results(const std::string& dir);

/// Coverage over time and over distance of one run from its trajectory.csv (columns found by
/// name; without a distance_m column the distance is summed from the true positions). Throws
/// std::runtime_error naming the file when it is missing or malformed.
void read_coverage_series(const std::string& run_dir, PlotLine& over_time, PlotLine& over_distance);

/// Writes results.csv, report.md and figures/ (two pictures per map and rate) into `dir` for
/// `results` (sorted there). Throws std::runtime_error naming what could not be written.
void write_bench_outputs(const std::string& dir, std::vector<RunResult> results,
                         const ReportOptions& options);

/// Copies the finished run folders of `from` into `to` (those not already finished there).
/// Returns how many were copied.
std::size_t copy_finished_runs(const std::string& from, const std::string& to);

}  // namespace rb5::bench
