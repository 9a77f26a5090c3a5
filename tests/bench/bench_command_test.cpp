// `rb5 bench` end to end with the rb5 program on two small worlds (seconds): a run is
// deterministic, the bench writes its files, resumes without rerunning, and --shard 1/2 +
// --shard 2/2 + --merge gives the same results as one bench.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_report.hpp"
#include "test_worlds.hpp"

namespace rb5::bench {
namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& args, const std::string& log) {
  const std::string cmd = std::string("'") + RB5_PROGRAM + "' " + args + " > '" + log + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(log);
  std::ostringstream s;
  s << in.rdbuf();
  r.output = s.str();
  return r;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json without_wall_clock(nlohmann::json j) {
  for (const std::string& k : wall_clock_keys()) j.erase(k);
  return j;
}

// results.csv without the wall-clock columns, one string per row.
std::vector<std::string> csv_without_wall_clock(const std::string& path) {
  std::istringstream in(read(path));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    f.push_back(cur);
    rows.push_back(f);
  }
  std::vector<std::string> out;
  if (rows.empty()) return out;
  std::vector<bool> keep;
  for (const std::string& h : rows[0]) {
    const auto& wall = wall_clock_keys();
    keep.push_back(std::find(wall.begin(), wall.end(), h) == wall.end());
  }
  for (const auto& r : rows) {
    std::string s;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i < keep.size() && keep[i]) s += r[i] + ",";
    }
    out.push_back(s);
  }
  return out;
}

class BenchCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempFolder("command");
    dir_->write("worlds/corridor.yaml", testing::kCorridorWorld);
    dir_->write("worlds/room.yaml", testing::kRoomWorld);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string grid_args() {
    return "bench --worlds '" + dir_->file("worlds") +
           "' --planners rb5 --rates 2 --seeds 1-2 --max-time 25";
  }
  static void check_resume();  // after the bench in "single"
  static void check_shards();
  static testing::TempFolder* dir_;
};

testing::TempFolder* BenchCommand::dir_ = nullptr;

TEST_F(BenchCommand, SameRunTwiceGivesTheSameMetrics) {
  const std::string world = dir_->file("worlds/corridor.yaml");
  for (const char* out : {"a", "b"}) {
    const Result r = run("explore --world '" + world + "' --seed 4 --max-time 30 --quiet --out '" +
                             dir_->file(out) + "'",
                         dir_->file(std::string(out) + ".log"));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const nlohmann::json a = nlohmann::json::parse(read(dir_->file("a/metrics.json")));
  const nlohmann::json b = nlohmann::json::parse(read(dir_->file("b/metrics.json")));
  EXPECT_GT(a.at("planning_steps").get<int>(), 30);
  EXPECT_EQ(without_wall_clock(a), without_wall_clock(b)) << a.dump(1) << "\n" << b.dump(1);
  EXPECT_EQ(read(dir_->file("a/trajectory.csv")), read(dir_->file("b/trajectory.csv")));
}

// One test for the bench of two maps and what is made from it (resume, shards), so that the
// bench runs once.
TEST_F(BenchCommand, TwoMapBenchResumesAndShardsMergeToTheSame) {
  const Result single =
      run(grid_args() + " --jobs 2 --out '" + dir_->file("single") + "'", dir_->file("single.log"));
  ASSERT_EQ(single.status, 0) << single.output;
  const fs::path out = dir_->file("single");
  const std::vector<std::string> names = {"corridor__rb5__2hz__s1", "corridor__rb5__2hz__s2",
                                          "room__rb5__2hz__s1", "room__rb5__2hz__s2"};
  for (const std::string& n : names) {
    EXPECT_TRUE(fs::is_regular_file(out / n / "metrics.json")) << n;
    ASSERT_TRUE(fs::is_regular_file(out / n / "run.json")) << n;
    const nlohmann::json run = nlohmann::json::parse(read((out / n / "run.json").string()));
    EXPECT_GT(run.at("cpu_time_s").get<double>(), 0.0) << n;
    EXPECT_GT(fs::file_size(out / n / "exploration.png"), 1000u) << n;
    EXPECT_FALSE(fs::exists(out / (n + ".partial"))) << n;
  }
  const std::vector<std::string> csv = csv_without_wall_clock((out / "results.csv").string());
  ASSERT_EQ(csv.size(), 5u);
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(csv[i + 1].rfind(names[i] + ",", 0), 0u);
  EXPECT_NE(csv[0].find("distance_to_90_m"), std::string::npos);
  EXPECT_NE(csv[0].find("interventions_per_hour"), std::string::npos);
  // The run's metrics.json values are in its row.
  const nlohmann::json m = nlohmann::json::parse(read((out / names[0] / "metrics.json").string()));
  std::string coverage_field = ",";
  coverage_field += m.at("coverage").dump();
  coverage_field += ',';
  EXPECT_NE(csv[1].find(coverage_field), std::string::npos) << csv[1];
  const std::string md = read((out / "report.md").string());
  EXPECT_NE(md.find("| corridor | 2 | rb5 | 2 ("), std::string::npos) << md;
  EXPECT_NE(md.find("| room | 2 | rb5 | 2 ("), std::string::npos) << md;
  EXPECT_NE(md.find("Made by `rb5 bench --worlds"), std::string::npos);
  EXPECT_NE(md.find("x real time per core"), std::string::npos);
  for (const char* f :
       {"figures/corridor__2hz__coverage_time.png", "figures/corridor__2hz__coverage_distance.png",
        "figures/room__2hz__coverage_time.png", "figures/room__2hz__coverage_distance.png"}) {
    EXPECT_GT(fs::file_size(out / f), 1000u) << f;
    EXPECT_NE(md.find(f), std::string::npos) << f;
  }
  check_resume();
  check_shards();
}

void BenchCommand::check_resume() {
  SCOPED_TRACE("resume");
  const std::string out = dir_->file("resume");
  fs::copy(dir_->file("single"), out, fs::copy_options::recursive);
  const auto stamp = fs::last_write_time(out + "/room__rb5__2hz__s1/metrics.json");
  fs::remove_all(out + "/corridor__rb5__2hz__s2");
  fs::create_directories(out + "/room__rb5__2hz__s2.partial");  // an interrupted run
  fs::rename(out + "/room__rb5__2hz__s2", out + "/room__rb5__2hz__s2.partial/old");
  const Result r = run(grid_args() + " --jobs 1 --out '" + out + "'", dir_->file("resume.log"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 ran, 2 already done, 0 failed"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(out + "/room__rb5__2hz__s1/metrics.json"), stamp);
  EXPECT_FALSE(fs::exists(out + "/room__rb5__2hz__s2.partial"));
  EXPECT_EQ(csv_without_wall_clock(out + "/results.csv"),
            csv_without_wall_clock(dir_->file("single/results.csv")));
}

void BenchCommand::check_shards() {
  SCOPED_TRACE("shards");
  for (const char* shard : {"1", "2"}) {
    const Result r = run(grid_args() + " --jobs 1 --shard " + shard + "/2 --out '" +
                             dir_->file(std::string("shard") + shard) + "'",
                         dir_->file(std::string("shard") + shard + ".log"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("2 ran, 0 already done"), std::string::npos) << r.output;
  }
  const Result m = run("bench --merge '" + dir_->file("shard1") + "' '" + dir_->file("shard2") +
                           "' --out '" + dir_->file("merged") + "'",
                       dir_->file("merge.log"));
  ASSERT_EQ(m.status, 0) << m.output;
  const std::vector<std::string> merged = csv_without_wall_clock(dir_->file("merged/results.csv"));
  EXPECT_EQ(merged.size(), 5u);
  EXPECT_EQ(merged, csv_without_wall_clock(dir_->file("single/results.csv")));
  EXPECT_TRUE(fs::is_regular_file(dir_->file("merged/figures/room__2hz__coverage_time.png")));
}

TEST_F(BenchCommand, BadInputIsNamed) {
  Result r = run("bench --worlds '" + dir_->file("nowhere") + "' --out '" + dir_->file("bad") + "'",
                 dir_->file("bad1.log"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("nowhere"), std::string::npos) << r.output;
  r = run(grid_args() + " --shard 3/2 --out '" + dir_->file("bad") + "'", dir_->file("bad2.log"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("3/2"), std::string::npos) << r.output;
  r = run(
      "bench --worlds '" + dir_->file("worlds") + "' --seeds 3-1 --out '" + dir_->file("bad") + "'",
      dir_->file("bad3.log"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("3-1"), std::string::npos) << r.output;
  r = run("bench --merge '" + dir_->file("nowhere") + "' --out '" + dir_->file("bad") + "'",
          dir_->file("bad4.log"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("nowhere"), std::string::npos) << r.output;
}

// --config reaches every run (a slower cruise speed drives less in the same time) and is
// recorded in run.json, results.csv and the report; a bad YAML is named before any run.
TEST_F(BenchCommand, ConfigIsGivenToEveryRunAndRecorded) {
  dir_->write("slow.yaml", "control:\n  cruise_speed_mps: 0.15\n");
  dir_->write("bad.yaml", "control:\n  cruise_speed_mps: 99\n");
  const std::string args = "bench --worlds '" + dir_->file("worlds/room.yaml") +
                           "' --planners rb5 --seeds 1 --max-time 20 --no-figures";
  const Result plain =
      run(args + " --out '" + dir_->file("cfg_plain") + "'", dir_->file("cfg_plain.log"));
  ASSERT_EQ(plain.status, 0) << plain.output;
  const Result slow = run(
      args + " --config '" + dir_->file("slow.yaml") + "' --out '" + dir_->file("cfg_slow") + "'",
      dir_->file("cfg_slow.log"));
  ASSERT_EQ(slow.status, 0) << slow.output;
  // The one run folder of a bench (its world label comes from the folders around room.yaml).
  const auto run_dir = [](const std::string& out) {
    for (const auto& entry : fs::directory_iterator(out)) {
      if (entry.is_directory() && entry.path().filename().string().ends_with("__rb5__2hz__s1")) {
        return entry.path().string() + "/";
      }
    }
    return out + "/none/";
  };
  const nlohmann::json run_plain =
      nlohmann::json::parse(read(run_dir(dir_->file("cfg_plain")) + "run.json"));
  const nlohmann::json run_slow =
      nlohmann::json::parse(read(run_dir(dir_->file("cfg_slow")) + "run.json"));
  EXPECT_EQ(run_plain.at("config"), "");
  EXPECT_EQ(run_slow.at("config"), fs::path(dir_->file("slow.yaml")).lexically_normal().string());
  const double d_plain =
      nlohmann::json::parse(read(run_dir(dir_->file("cfg_plain")) + "metrics.json"))
          .at("distance_m")
          .get<double>();
  const double d_slow =
      nlohmann::json::parse(read(run_dir(dir_->file("cfg_slow")) + "metrics.json"))
          .at("distance_m")
          .get<double>();
  EXPECT_GT(d_plain, 0.5);
  EXPECT_LT(d_slow, 0.8 * d_plain);
  // The config's path as one CSV field (built by appending: GCC 12's -Wrestrict misreads
  // "," + std::string&&).
  std::string config_field = ",";
  config_field += run_slow.at("config").get<std::string>();
  config_field += ",";
  EXPECT_NE(read(dir_->file("cfg_slow/results.csv")).find(config_field), std::string::npos);
  EXPECT_NE(read(dir_->file("cfg_slow/report.md")).find(" --config "), std::string::npos);
  // Resuming with another config is not "already done".
  const Result again =
      run(args + " --out '" + dir_->file("cfg_slow") + "'", dir_->file("cfg_again.log"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("1 ran, 0 already done"), std::string::npos) << again.output;

  const Result bad =
      run(args + " --config '" + dir_->file("bad.yaml") + "' --out '" + dir_->file("cfg_bad") + "'",
          dir_->file("cfg_bad.log"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("bad.yaml"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("cruise_speed_mps"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_->file("cfg_bad")));
}

TEST_F(BenchCommand, RunsEveryPlannerAndReportsTheirRatios) {
  const Result r = run("bench --worlds '" + dir_->file("worlds/room.yaml") +
                           "' --planners rb5,frontier,gap --seeds 1 --max-time 20 --out '" +
                           dir_->file("planners") + "'",
                       dir_->file("planners.log"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = read(dir_->file("planners/results.csv"));
  for (const char* planner : {"rb5", "frontier", "gap"}) {
    EXPECT_NE(csv.find(std::string(",") + planner + ","), std::string::npos) << planner << csv;
    // One run folder per planner (named world__planner__rate__seed), its metrics naming it.
    const std::string suffix = std::string("__") + planner + "__2hz__s1";
    int found = 0;
    for (const auto& entry : fs::directory_iterator(dir_->file("planners"))) {
      const std::string name = entry.path().filename().string();
      if (name.size() < suffix.size() ||
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
        continue;
      ++found;
      const nlohmann::json metrics = nlohmann::json::parse(read(entry.path() / "metrics.json"));
      EXPECT_EQ(metrics.at("planner"), planner);
      EXPECT_EQ(metrics.at("collisions"), 0) << planner;
    }
    EXPECT_EQ(found, 1) << planner;
  }
  const std::string report = read(dir_->file("planners/report.md"));
  EXPECT_NE(report.find("frontier"), std::string::npos) << report;
  EXPECT_NE(report.find("gap"), std::string::npos) << report;
}

}  // namespace
}  // namespace rb5::bench
