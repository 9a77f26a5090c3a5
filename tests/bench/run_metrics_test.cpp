// The metrics the bench reports and the simulator adds for it: distance_to_90_m (distance driven
// when coverage first reached 90 %, consistent with the trajectory's coverage-over-distance
// series) and interventions_per_hour.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/run_report.hpp"
#include "sim/simulation.hpp"
#include "sim/world_loader.hpp"
#include "test_worlds.hpp"

namespace rb5::bench {
namespace {

TEST(RunMetrics, DistanceToNinetyMatchesTheTrajectory) {
  testing::TempFolder dir("metrics_d90");
  const sim::World world = sim::load_world(dir.write("corridor.yaml", testing::kCorridorWorld));
  sim::SimulationConfig config;
  config.max_time_s = 150.0;
  config.pose_mode = sim::PoseMode::kSlam;
  config.seed = 3;
  sim::Simulation s(world, config);
  s.run();
  const sim::RunMetrics& m = s.metrics();
  ASSERT_TRUE(m.t90_s.has_value()) << "coverage " << m.coverage;
  ASSERT_TRUE(m.distance_to_90_m.has_value());
  EXPECT_GT(*m.distance_to_90_m, 1.0);
  EXPECT_LE(*m.distance_to_90_m, m.distance_m);
  // The trajectory's odometer brackets it: the last sample at or before T90 has driven no more,
  // the first one after it no less.
  const auto& traj = s.trajectory();
  double before = 0.0, after = m.distance_m;
  for (const sim::TrajectorySample& p : traj) {
    if (p.time_s <= *m.t90_s) before = p.distance_m;
    if (p.time_s > *m.t90_s) {
      after = p.distance_m;
      break;
    }
  }
  EXPECT_LE(before, *m.distance_to_90_m + 1e-9);
  EXPECT_GE(after, *m.distance_to_90_m - 1e-9);
  EXPECT_NEAR(traj.back().distance_m, m.distance_m, 1e-9);
  // Monotone odometer.
  for (std::size_t i = 1; i < traj.size(); ++i) {
    EXPECT_GE(traj[i].distance_m, traj[i - 1].distance_m);
  }
  EXPECT_DOUBLE_EQ(m.interventions_per_hour,
                   static_cast<double>(m.interventions) * 3600.0 / m.sim_time_s);

  sim::write_run_report(s, dir.file("out"));
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.file("out/metrics.json")));
  EXPECT_DOUBLE_EQ(j.at("distance_to_90_m").get<double>(), *m.distance_to_90_m);
  EXPECT_DOUBLE_EQ(j.at("interventions_per_hour").get<double>(), m.interventions_per_hour);
  std::ifstream csv(dir.file("out/trajectory.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "distance_m");
}

TEST(RunMetrics, NotReachedIsNull) {
  testing::TempFolder dir("metrics_null");
  const sim::World world = sim::load_world(dir.write("corridor.yaml", testing::kCorridorWorld));
  sim::SimulationConfig config;
  config.max_time_s = 3.0;
  sim::Simulation s(world, config);
  s.run();
  EXPECT_FALSE(s.metrics().distance_to_90_m.has_value());
  const nlohmann::json j = sim::metrics_json(s);
  EXPECT_TRUE(j.at("distance_to_90_m").is_null());
  EXPECT_TRUE(j.at("t90_s").is_null());
  EXPECT_DOUBLE_EQ(j.at("interventions_per_hour").get<double>(), 0.0);
}

}  // namespace
}  // namespace rb5::bench
