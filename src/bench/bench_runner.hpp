// Runs a bench plan: one `rb5 explore` process per run (the same program, as a subprocess), up
// to `jobs` at a time. A run writes into <out>/<run folder>.partial/ (with its log.txt) and is
// renamed to <out>/<run folder>/ only when it succeeded, so a run folder is always complete and
// an interrupted bench resumes where it stopped: finished runs are not run again.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "bench/bench_plan.hpp"

namespace rb5::bench {

struct RunnerOptions {
  std::string program;  ///< the rb5 executable
  std::string out_dir;
  std::size_t jobs = 1;  ///< runs in parallel, >= 1
  /// Whether `rb5 explore` takes --planner. Without it only planner rb5 can run (without the
  /// flag); the other planners' runs fail with a message saying so.
  bool explore_has_planner = false;
  /// Wall-clock limit of one run [s]; 0 = none. A run over it is killed and recorded as timed
  /// out (its folder holds run.json with timeout_s and a metrics.json with end_reason
  /// "timed_out"), and the bench goes on. A timed-out run is run again only under a longer
  /// limit (or none).
  double run_timeout_s = 0.0;
  /// Called after each run with a one-line summary (may be empty).
  std::function<void(const std::string&)> log;
};

struct RunnerSummary {
  std::size_t already_done = 0;
  std::size_t ran = 0;
  std::vector<std::string> timed_out;  ///< run folders killed at the wall-clock limit
  std::vector<std::string> failures;   ///< "<run folder>: why" for each failed run
};

/// The progress part of a runner line: "elapsed 1m05s, ETA 3m10s" from the wall time since the
/// start, the runs finished and the runs to do (ETA: the mean wall time per finished run so far
/// times those left; "ETA ?" before the first).
std::string progress_text(double elapsed_s, std::size_t finished, std::size_t todo);

/// The arguments after the program for one run (explore ... --out <dir> --quiet).
std::vector<std::string> explore_arguments(const BenchRun& run, const std::string& run_dir,
                                           bool pass_planner);

/// Runs every unfinished run of `runs`. Throws std::invalid_argument for jobs == 0 and
/// std::runtime_error when the output folder cannot be made; a failing run is a failure in the
/// summary (its log stays in the .partial folder), not an exception.
RunnerSummary run_plan(const std::vector<BenchRun>& runs, const RunnerOptions& options);

/// True when `program explore --help` mentions --planner.
bool explore_supports_planner(const std::string& program);

}  // namespace rb5::bench
