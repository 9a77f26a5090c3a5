// results.csv and report.md from hand-made metrics: one row per run with every key, the medians
// over seeds with "not reached", and the rb5 / frontier and rb5 / gap ratios.
#include "bench/bench_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace rb5::bench {
namespace {

RunResult result(const std::string& world, const std::string& planner, std::uint64_t seed,
                 double coverage, nlohmann::json t90, nlohmann::json d90) {
  RunResult r;
  r.run.world = {world, "/maps/" + world + ".yaml"};
  r.run.planner = planner;
  r.run.rate_hz = 2.0;
  r.run.seed = seed;
  r.run.max_time_s = 600.0;
  r.metrics = {{"world", world},
               {"end_reason", "max_time"},
               {"coverage", coverage},
               {"t90_s", t90},
               {"t99_s", nullptr},
               {"distance_to_90_m", d90},
               {"collisions", 0},
               {"interventions", 1},
               {"interventions_per_hour", 6.0},
               {"planning_ms_mean", 1.5},
               {"planning_ms_max", 4.0},
               {"intervention_log", nlohmann::json::array({1, 2})}};
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(BenchReport, MedianCountsNotReachedAsLargest) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 2.0, 3.0}), 2.5);
  EXPECT_DOUBLE_EQ(median({inf, 1.0, 2.0}), 2.0);
  EXPECT_TRUE(std::isinf(median({inf, inf, 2.0})));
  EXPECT_TRUE(std::isinf(median({inf, 2.0})));
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(BenchReport, CsvHasOneRowPerRunAndEveryKey) {
  std::vector<RunResult> rs = {result("b_map", "gap", 1, 0.5, nullptr, nullptr),
                               result("a_map", "rb5", 2, 0.95, 100.0, 20.5),
                               result("a_map", "rb5", 1, 0.97, 90.0, 18.0)};
  rs[0].metrics["only_here"] = "x,y";
  rs[2].cpu_time_s = 12.5;
  rs[1].run.config_path = "/cfg/on.yaml";
  sort_results(rs);
  const std::vector<std::string> l = lines(results_csv(rs));
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0],
            "run,world_label,run_planner,run_rate_hz,run_seed,run_max_time_s,run_config,"
            "run_cpu_time_s,collisions,coverage,"
            "distance_to_90_m,"
            "end_reason,intervention_log,interventions,interventions_per_hour,only_here,"
            "planning_ms_max,planning_ms_mean,t90_s,t99_s,world");
  EXPECT_EQ(l[1],
            "a_map__rb5__2hz__s1,a_map,rb5,2,1,600.0,,12.5,0,0.97,18.0,max_time,2,1,6.0,,4.0,1.5,"
            "90.0,,a_map");
  EXPECT_EQ(l[2].rfind("a_map__rb5__2hz__s2,a_map,rb5,2,2,600.0,/cfg/on.yaml,", 0), 0u);
  EXPECT_EQ(l[3],
            "b_map__gap__2hz__s1,b_map,gap,2,1,600.0,,,0,0.5,,max_time,2,1,6.0,\"x,y\",4.0,"
            "1.5,,,b_map");
}

TEST(BenchReport, ReportHasMediansAndRatios) {
  std::vector<RunResult> rs;
  // rb5: T90 90/100/not reached -> median 100 s; distance 18/20/- -> 20 m.
  rs.push_back(result("a_map", "rb5", 1, 0.97, 90.0, 18.0));
  rs.push_back(result("a_map", "rb5", 2, 0.95, 100.0, 20.0));
  rs.push_back(result("a_map", "rb5", 3, 0.80, nullptr, nullptr));
  // frontier: 200 s / 80 m on both seeds.
  rs.push_back(result("a_map", "frontier", 1, 0.96, 200.0, 80.0));
  rs.push_back(result("a_map", "frontier", 2, 0.96, 200.0, 80.0));
  // gap never reaches 90 %.
  rs.push_back(result("a_map", "gap", 1, 0.40, nullptr, nullptr));
  for (RunResult& r : rs) {
    r.metrics["sim_time_s"] = 600.0;
    r.cpu_time_s = 2.0;
  }
  rs[0].cpu_time_s = std::numeric_limits<double>::quiet_NaN();  // unknown: left out
  const std::string md = report_md(rs, {"rb5 bench --worlds x", true});
  EXPECT_NE(md.find("Simulator speed: 3000 s simulated in 10 s of CPU time over 5 runs, 300x real "
                    "time per core."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Made by `rb5 bench --worlds x`"), std::string::npos);
  EXPECT_NE(md.find("| a_map | 2 | rb5 | 3 (2) | 95.0 | 100 | not reached | 20 | 0.0 | 6.0 | "
                    "1.50 | 4.00 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| a_map | 2 | frontier | 2 (2) | 96.0 | 200 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| a_map | 2 | gap | 1 (0) | 40.0 | not reached |"), std::string::npos) << md;
  // Ratios: distance 20 / 80, time 100 / 200; against gap there is nothing to divide by.
  EXPECT_NE(md.find("| a_map | 2 | 0.25 | 0.50 | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("figures/a_map__2hz__coverage_time.png"), std::string::npos);
  EXPECT_NE(md.find("figures/a_map__2hz__coverage_distance.png"), std::string::npos);
  EXPECT_NE(md.find("a_map__gap__2hz__s1/exploration.png"), std::string::npos);
}

}  // namespace
}  // namespace rb5::bench
