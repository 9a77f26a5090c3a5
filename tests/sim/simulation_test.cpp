// End to end: a short world explored by the real exploration core in the simulator, with the
// run's files written and read back.
#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/run_report.hpp"
#include "sim/world_loader.hpp"
#include "test_files.hpp"

namespace rb5::sim {
namespace {

using testing::TempDir;

// A 12 m corridor (2.0 m clear) with a dead end and a crate near its left wall.
const char* kCorridor = R"(rb5_world: 1
name: short-corridor
start: {x_m: 1.0, y_m: 1.1, yaw_deg: 0}
boundary: [[0, 0], [12.2, 0], [12.2, 2.2], [0, 2.2]]
walls:
  - polyline: [[0, 0], [12.2, 0], [12.2, 2.2], [0, 2.2]]
    closed: true
    thickness_m: 0.2
obstacles:
  - name: crate
    box: {centre: [6.0, 1.8], size: [0.4, 0.4]}
    height_m: 0.5
)";

TEST(Simulation, ShortCorridorEndToEnd) {
  TempDir dir;
  const World world = load_world(dir.write("corridor.yaml", kCorridor));
  SimulationConfig config;
  config.max_time_s = 150.0;
  config.pose_mode = PoseMode::kSlam;
  config.seed = 3;
  Simulation sim(world, config);
  sim.run();
  const RunMetrics& m = sim.metrics();
  EXPECT_TRUE(sim.finished());
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.coverage, 0.9) << "end: " << m.end_reason;
  EXPECT_GT(m.distance_m, 3.0);
  EXPECT_GT(m.planning_steps, 20u);
  EXPECT_LE(m.sim_time_s, config.max_time_s + 1e-9);
  ASSERT_TRUE(m.t90_s.has_value());
  EXPECT_LE(*m.t90_s, m.sim_time_s);
  // The crate was seen and got a snapshot.
  ASSERT_FALSE(sim.snapshots().empty());
  EXPECT_EQ(sim.snapshots().front().obstacle, "crate");
  // The true trajectory never overlapped the walls (the body stops on contact).
  const CollisionMap collision(world.grid, config.core.robot);
  for (const TrajectorySample& s : sim.trajectory()) EXPECT_FALSE(collision.collides(s.true_map));

  write_run_report(sim, dir.file("out"));
  std::ifstream in(dir.file("out/metrics.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"coverage", "collisions", "interventions", "stuck_events", "distance_m",
                          "sim_time_s", "wall_time_s", "t90_s", "t99_s", "planning_steps",
                          "planning_ms_mean", "planning_ms_max", "standing_s", "standing_max_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["coverage"].get<double>(), m.coverage);
  EXPECT_GT(std::filesystem::file_size(dir.file("out/exploration.png")), 10000u);
  EXPECT_GT(std::filesystem::file_size(dir.file("out/exploration.svg")), 10000u);
  std::ifstream csv(dir.file("out/trajectory.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time_s,true_x_m", 0), 0u);
  const nlohmann::json stack =
      nlohmann::json::parse(std::ifstream(dir.file("out/coverage_stack.json")));
  EXPECT_EQ(stack.size(), sim.explorer().coverage_stack().size());
}

// Standing is the time the explorer, driving itself, commands neither speed nor turn: the first
// plan 3 s late (a slow computer) is 3 s standing at the start, one stand of at least that long.
TEST(Simulation, CountsTheTimeTheExplorerStandsStill) {
  TempDir dir;
  const World world = load_world(dir.write("corridor.yaml", kCorridor));
  SimulationConfig config;
  config.max_time_s = 8.0;
  config.compute.busy_probability = 0.0;
  config.compute.latency_jitter_s = 0.0;
  Simulation prompt(world, config);
  prompt.run();
  config.compute.latency_mean_s = 3.0;
  Simulation late(world, config);
  late.run();
  EXPECT_LT(prompt.metrics().standing_max_s, 1.0);
  EXPECT_GE(late.metrics().standing_max_s, 2.9);
  EXPECT_GE(late.metrics().standing_s, late.metrics().standing_max_s - 1e-9);
  EXPECT_LE(late.metrics().standing_s, late.metrics().sim_time_s);
  EXPECT_GT(late.metrics().standing_s, prompt.metrics().standing_s + 2.5);
}

TEST(Simulation, SameSeedSameRun) {
  TempDir dir;
  const World world = load_world(dir.write("corridor.yaml", kCorridor));
  SimulationConfig config;
  config.max_time_s = 20.0;
  config.pose_mode = PoseMode::kSlam;
  Simulation a(world, config), b(world, config);
  a.run();
  b.run();
  ASSERT_EQ(a.trajectory().size(), b.trajectory().size());
  EXPECT_DOUBLE_EQ(a.trajectory().back().true_map.x_m, b.trajectory().back().true_map.x_m);
  EXPECT_DOUBLE_EQ(a.metrics().coverage, b.metrics().coverage);
}

}  // namespace
}  // namespace rb5::sim
