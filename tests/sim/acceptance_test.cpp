// The simulator issue's acceptance, as `rb5 explore` runs it (default seed 1, SLAM-like pose,
// default latency and busy periods): hallway-loop explored to >= 95 % with no collision at 1 Hz
// and at 10 Hz planning; hallway-tunnel's far end reached with no collision and a person's help
// at the tunnel entrance. Slow in a sanitizer build (whole runs), so labelled `sim` and
// `acceptance`.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "sim/simulation.hpp"
#include "sim/world_loader.hpp"

namespace rb5::sim {
namespace {

RunMetrics explore(const std::string& world_name, double rate_hz, double max_time_s,
                   std::vector<Intervention>* interventions = nullptr, std::uint64_t seed = 1) {
  const std::string path = std::string(RB5_SOURCE_DIR) + "/worlds/" + world_name + ".yaml";
  const Config core;
  WorldLoadOptions load;
  load.robot = core.robot;
  const World world = load_world(path, load);
  // As `rb5 explore` runs it: the default latency and busy model, seed 1, the SLAM-like pose.
  SimulationConfig config;
  config.core = core;
  config.compute.planning_rate_hz = rate_hz;
  config.seed = seed;
  config.max_time_s = max_time_s;
  config.pose_mode = PoseMode::kSlam;
  Simulation sim(world, config);
  sim.run();
  if (interventions != nullptr) *interventions = sim.interventions();
  return sim.metrics();
}

TEST(Acceptance, HallwayLoopAtOneHertz) {
  const RunMetrics m = explore("hallway-loop", 1.0, 1200.0);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GE(m.coverage, 0.95) << "end: " << m.end_reason;
}

TEST(Acceptance, HallwayLoopAtTenHertz) {
  const RunMetrics m = explore("hallway-loop", 10.0, 1200.0);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GE(m.coverage, 0.95) << "end: " << m.end_reason;
}

TEST(Acceptance, HallwayTunnelReachesTheFarEndWithHelpAtTheEntrance) {
  std::vector<Intervention> interventions;
  const RunMetrics m = explore("hallway-tunnel", 2.0, 1200.0, &interventions);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_TRUE(m.goal_reached) << "end: " << m.end_reason;
  // A person drove it through the constriction (x 25.65-26.55, y 25.0-25.8): an intervention
  // that started within 3 m of it.
  bool at_entrance = false;
  for (const Intervention& iv : interventions) {
    at_entrance = at_entrance || (iv.start_true_map.position() - Vec2(26.1, 24.6)).norm() < 3.0;
  }
  EXPECT_TRUE(at_entrance) << interventions.size() << " interventions, none at the entrance";
}

// Seed 11 drifts the SLAM pose by up to 1.6 m: P holds the tunnel's first metres west of where V
// (fixed in the map frame) has it. Frontiers count within explorer.boundary_tolerance_m of V, so
// the explorer asks for help at the entrance instead of ending "done" at 58 % (as it did).
TEST(Acceptance, HallwayTunnelWithStrongDriftStillReachesTheFarEnd) {
  const RunMetrics m = explore("hallway-tunnel", 2.0, 1200.0, nullptr, 11);
  EXPECT_GT(m.max_pose_error_m, 1.0) << "seed 11 no longer drifts strongly: pick another seed";
  EXPECT_EQ(m.collisions, 0);
  EXPECT_NE(m.end_reason, "done");
  EXPECT_TRUE(m.goal_reached) << "end: " << m.end_reason << ", coverage " << m.coverage;
}

}  // namespace
}  // namespace rb5::sim
