// The bench runner's wall-clock limit per run, with a stand-in program (a shell script) instead
// of rb5 explore: a run over the limit is killed and recorded as timed out, the other runs go
// on, and a resumed bench runs it again only under a longer limit. And the progress line's ETA.
#include "bench/bench_runner.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_folder.hpp"
#include "bench/bench_report.hpp"
#include "test_worlds.hpp"

namespace rb5::bench {
namespace {

namespace fs = std::filesystem;

// Takes rb5 explore's arguments; a run of world "slow" sleeps (a hung run), any other writes a
// metrics.json and a trajectory.csv into its --out folder and exits 0.
constexpr const char* kStandIn = R"(#!/bin/sh
out=""; prev=""
for a in "$@"; do
  if [ "$prev" = "--out" ]; then out="$a"; fi
  prev="$a"
done
case "$out" in
  *slow*) exec sleep 30 ;;
esac
echo '{"end_reason": "max_time", "coverage": 0.5, "sim_time_s": 10}' > "$out/metrics.json"
printf 'time_s,coverage,distance_m\n0,0,0\n10,0.5,1\n' > "$out/trajectory.csv"
)";

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(BenchRunner, ARunOverTheWallLimitIsKilledAndRecordedAsTimedOut) {
  const testing::TempFolder dir("runner");
  const std::string program = dir.write("stand-in.sh", kStandIn);
  fs::permissions(program, fs::perms::owner_all);
  std::vector<BenchRun> runs(2);
  runs[0].world = {"slow", dir.file("slow.yaml")};
  runs[1].world = {"quick", dir.file("quick.yaml")};
  for (BenchRun& r : runs) r.planner = "rb5";
  RunnerOptions options;
  options.program = program;
  options.out_dir = dir.file("out");
  options.jobs = 1;  // the quick run waits for the slow one: the limit must free the slot
  options.run_timeout_s = 0.5;
  std::vector<std::string> lines;
  options.log = [&](const std::string& s) { lines.push_back(s); };

  const auto t0 = std::chrono::steady_clock::now();
  const RunnerSummary summary = run_plan(runs, options);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(wall_s, 10.0);  // the 30 s sleep was cut at the limit
  EXPECT_EQ(summary.ran, 2u);
  EXPECT_TRUE(summary.failures.empty());
  ASSERT_EQ(summary.timed_out.size(), 1u);
  EXPECT_EQ(summary.timed_out[0], run_folder_name(runs[0]));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("TIMED OUT"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("ETA"), std::string::npos) << lines[0];

  const std::string slow = dir.file("out/" + run_folder_name(runs[0]));
  const nlohmann::json metrics = read_json(slow + "/metrics.json");
  EXPECT_EQ(metrics.at("end_reason"), "timed_out");
  EXPECT_GE(metrics.at("wall_time_s").get<double>(), 0.5);
  EXPECT_EQ(read_json(slow + "/run.json").at("timeout_s").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(recorded_timeout_s(options.out_dir, runs[0]), 0.5);
  EXPECT_DOUBLE_EQ(recorded_timeout_s(options.out_dir, runs[1]), 0.0);

  // Recorded, not lost: results.csv has its row, report.md lists it and leaves it out of the
  // medians (and from the pictures: it has no trajectory).
  const std::vector<RunResult> results = load_results(options.out_dir);
  ASSERT_EQ(results.size(), 2u);
  write_bench_outputs(options.out_dir, results, {"test", true});  // pictures without it
  std::ifstream csv_in(options.out_dir + "/results.csv");
  std::ostringstream csv;
  csv << csv_in.rdbuf();
  EXPECT_NE(csv.str().find(run_folder_name(runs[0]) + ","), std::string::npos) << csv.str();
  EXPECT_NE(csv.str().find("timed_out"), std::string::npos) << csv.str();
  const std::string md = report_md(results, {"test", false});
  EXPECT_NE(md.find("**1 run timed out**"), std::string::npos) << md;
  EXPECT_NE(md.find("| slow | 2 | rb5 | 0 (0) + 1 timed out |"), std::string::npos) << md;
  EXPECT_NE(md.find(" s wall, limit 0.5 s) |"), std::string::npos) << md;

  // Resumed under the same limit: nothing to do; under a longer one: the timed-out run again.
  lines.clear();
  EXPECT_EQ(run_plan(runs, options).already_done, 2u);
  options.run_timeout_s = 0.7;
  const RunnerSummary again = run_plan(runs, options);
  EXPECT_EQ(again.already_done, 1u);
  EXPECT_EQ(again.timed_out.size(), 1u);
}

TEST(BenchRunner, ProgressLineEstimatesTheTimeLeftFromTheRunsSoFar) {
  EXPECT_EQ(progress_text(60.0, 1, 4), "elapsed 1m00s, ETA 3m00s");
  EXPECT_EQ(progress_text(3725.0, 5, 10), "elapsed 1h02m, ETA 1h02m");
  EXPECT_EQ(progress_text(5.0, 0, 4), "elapsed 0m05s, ETA ?");
}

}  // namespace
}  // namespace rb5::bench
