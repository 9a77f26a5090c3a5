// Short runs of each baseline planner on the shipped hallway loop: the same simulator, camera,
// body and SLAM drift as rb5's runs; only the exploration decision differs.
#include <gtest/gtest.h>

#include <string>

#include "sim/simulation.hpp"
#include "sim/world_loader.hpp"
#include "sim/world_paths.hpp"

namespace rb5::sim {
namespace {

RunMetrics run(baselines::PlannerKind kind, double max_time_s, bool unknown_blocks_turns = false) {
  const World world = load_world(resolve_world_path("hallway-loop"), WorldLoadOptions{});
  SimulationConfig config;
  config.pose_mode = PoseMode::kSlam;
  config.seed = 1;
  config.max_time_s = max_time_s;
  config.planner.kind = kind;
  config.planner.frontier.unknown_blocks_turns = unknown_blocks_turns;
  Simulation sim(world, config);
  sim.run();
  EXPECT_EQ(sim.planner().name(), std::string(baselines::to_string(kind)));
  if (kind != baselines::PlannerKind::kRb5) {
    EXPECT_THROW(sim.explorer(), std::logic_error);
  }
  return sim.metrics();
}

TEST(BaselineRun, FrontierExploresTheHallwayLoopWithoutCollisions) {
  // With never-seen cells blocking turns (rb5's rule): by default the baseline turns into them
  // as move_base does and clips the loop's first unseen inner corner (seed 1, t = 67 s).
  const RunMetrics m = run(baselines::PlannerKind::kFrontier, 150.0, true);
  EXPECT_EQ(m.planner, "frontier");
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.coverage, 0.15) << "end: " << m.end_reason;
  EXPECT_GT(m.distance_m, 10.0);
}

TEST(BaselineRun, GapFollowerDrivesTheHallwayLoopWithoutCollisions) {
  const RunMetrics m = run(baselines::PlannerKind::kGap, 150.0);
  EXPECT_EQ(m.planner, "gap");
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GT(m.coverage, 0.3) << "end: " << m.end_reason;
  EXPECT_GT(m.distance_m, 5.0);
}

}  // namespace
}  // namespace rb5::sim
