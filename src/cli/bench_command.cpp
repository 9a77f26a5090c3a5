// `rb5 bench`: sweeps worlds x planners x rates x seeds, one `rb5 explore` subprocess per run,
// and writes results.csv, report.md and pictures; `--merge` joins the folders of shards. See
// docs/bench.md.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_folder.hpp"
#include "bench/bench_plan.hpp"
#include "bench/bench_report.hpp"
#include "bench/bench_runner.hpp"
#include "cli/commands.hpp"
#include "config/config_yaml.hpp"

namespace rb5::cli {

namespace {

struct BenchOptions {
  std::vector<std::string> worlds;
  std::string planners = "rb5,frontier,gap";
  std::string rates = "2";
  std::string seeds = "1-3";
  double max_time_s = 7200.0;
  double run_timeout_s = 0.0;  // wall-clock limit per run, 0 = none
  std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
  std::string out_dir = "bench-out";
  std::string shard;
  std::vector<std::string> merge;
  bool no_figures = false;
  std::string config_path;  // exploration-core YAML given to every run; empty: the defaults
  std::string command;      // the command line, for the report
};

std::string self_program() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("bench: cannot find this program (/proc/self/exe)");
  return p.string();
}

// The command as the report prints it (the options as given or defaulted).
std::string command_line(const BenchOptions& o) {
  std::ostringstream c;
  c << "rb5 bench";
  auto list = [&](const char* flag, const std::vector<std::string>& v) {
    if (v.empty()) return;
    c << ' ' << flag << ' ';
    for (std::size_t i = 0; i < v.size(); ++i) c << (i ? "," : "") << v[i];
  };
  if (!o.merge.empty()) {
    c << " --merge";
    for (const std::string& d : o.merge) c << ' ' << d;
  } else {
    list("--worlds", o.worlds);
    c << " --planners " << o.planners << " --rates " << o.rates << " --seeds " << o.seeds
      << " --max-time " << o.max_time_s << " --jobs " << o.jobs;
    if (o.run_timeout_s > 0.0) c << " --run-timeout " << o.run_timeout_s;
    if (!o.config_path.empty()) c << " --config " << o.config_path;
    if (!o.shard.empty()) c << " --shard " << o.shard;
  }
  c << " --out " << o.out_dir;
  if (o.no_figures) c << " --no-figures";
  return c.str();
}

int run_merge(const BenchOptions& o) {
  std::size_t copied = 0;
  for (const std::string& dir : o.merge) copied += bench::copy_finished_runs(dir, o.out_dir);
  const std::vector<bench::RunResult> results = bench::load_results(o.out_dir);
  bench::write_bench_outputs(o.out_dir, results, {o.command, !o.no_figures});
  std::printf(
      "rb5 bench: merged %zu run folders into %s (%zu runs); wrote results.csv, "
      "report.md%s\n",
      copied, o.out_dir.c_str(), results.size(), o.no_figures ? "" : ", figures/");
  return 0;
}

int run_bench(const BenchOptions& o) {
  if (!o.merge.empty()) return run_merge(o);
  if (o.worlds.empty()) throw std::runtime_error("bench: --worlds is required (or --merge)");
  bench::BenchGrid grid;
  grid.worlds = bench::find_worlds(o.worlds);
  grid.planners = bench::parse_planners(o.planners);
  grid.rates_hz = bench::parse_rates(o.rates);
  grid.seeds = bench::parse_seeds(o.seeds);
  grid.max_time_s = o.max_time_s;
  if (!o.config_path.empty()) {
    // Checked once here (the error names the file and the key) rather than in every run; the
    // runs get the absolute path, so the run folders say which file they ran.
    (void)load_config_yaml(o.config_path);
    grid.config_path = std::filesystem::absolute(o.config_path).lexically_normal().string();
  }
  std::vector<bench::BenchRun> plan = bench::make_plan(grid);
  if (!o.shard.empty()) plan = bench::shard_of(plan, bench::parse_shard(o.shard));

  bench::RunnerOptions runner;
  runner.program = self_program();
  runner.out_dir = o.out_dir;
  runner.jobs = o.jobs;
  runner.run_timeout_s = o.run_timeout_s;
  runner.explore_has_planner = bench::explore_supports_planner(runner.program);
  runner.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  std::fprintf(stderr, "rb5 bench: %zu runs (%zu worlds) into %s, %zu in parallel\n", plan.size(),
               grid.worlds.size(), o.out_dir.c_str(), o.jobs);
  const bench::RunnerSummary summary = bench::run_plan(plan, runner);

  // The report covers this plan's finished runs.
  std::vector<bench::RunResult> results;
  for (bench::RunResult& r : bench::load_results(o.out_dir)) {
    for (const bench::BenchRun& p : plan) {
      if (bench::run_folder_name(p) == bench::run_folder_name(r.run)) {
        results.push_back(std::move(r));
        break;
      }
    }
  }
  bench::write_bench_outputs(o.out_dir, results, {o.command, !o.no_figures});
  std::printf(
      "rb5 bench: %zu ran, %zu already done, %zu failed, %zu timed out (recorded); wrote "
      "%s/results.csv, report.md%s\n",
      summary.ran, summary.already_done, summary.failures.size(), summary.timed_out.size(),
      o.out_dir.c_str(), o.no_figures ? "" : ", figures/");
  for (const std::string& t : summary.timed_out) {
    std::fprintf(stderr, "timed out (recorded): %s\n", t.c_str());
  }
  for (const std::string& f : summary.failures) std::fprintf(stderr, "failed: %s\n", f.c_str());
  return summary.failures.empty() ? 0 : 1;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Sweeps worlds x planners x rates x seeds (one `rb5 explore` per run, in parallel, "
      "resumable, shardable) and writes results.csv, report.md and pictures; see docs/bench.md");
  CLI::Option* worlds =
      cmd->add_option("--worlds", options->worlds,
                      "folders (every *.yaml under them) or world / map YAML files")
          ->delimiter(',');
  cmd->add_option("--planners", options->planners, "rb5,frontier,gap")->capture_default_str();
  cmd->add_option("--rates", options->rates, "planning rates [Hz], 0.5-10, e.g. 0.5,1,2,10")
      ->capture_default_str();
  cmd->add_option("--seeds", options->seeds, "seeds: 1-3, 1,2,5 or 1-3,7")->capture_default_str();
  cmd->add_option("--max-time", options->max_time_s, "simulated time limit per run [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--run-timeout", options->run_timeout_s,
                  "wall-clock limit of one run [s], 0 = none; a run over it is killed and "
                  "recorded as timed out")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--jobs", options->jobs, "runs in parallel")
      ->check(CLI::Range(std::size_t{1}, std::size_t{256}))
      ->capture_default_str();
  cmd->add_option("--out", options->out_dir, "bench folder (run folders, results, report)")
      ->capture_default_str();
  cmd->add_option("--shard", options->shard, "run only slice i of n of the sweep, as i/n");
  cmd->add_option("--merge", options->merge,
                  "join these bench folders (shards) into --out and write the report there")
      ->excludes(worlds);
  cmd->add_option("--config", options->config_path,
                  "exploration-core configuration YAML given to every run (rb5 explore --config); "
                  "recorded in run.json, results.csv and the report")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-figures", options->no_figures, "skip the coverage pictures");
  cmd->callback([options] {
    options->command = command_line(*options);
    const int rc = run_bench(*options);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace rb5::cli
