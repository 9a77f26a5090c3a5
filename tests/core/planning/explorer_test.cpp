// Explorer (Algorithm 1 as an object) in a small closed loop: synthetic scans of wall segments,
// unicycle motion, planning at 2 Hz and control at 20 Hz.
#include "explorer/explorer.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "config/config.hpp"
#include "perception/synthetic_scene.hpp"
#include "synthetic_scan.hpp"

namespace rb5 {
namespace {

using test::Segment;

struct World {
  std::vector<Segment> walls;
  Pose2 pose;
  double time_s = 0.0;
  int collisions = 0;
  std::vector<ExplorerState> states;

  /// Smallest distance from the footprint to a wall point [m] (0 = touching).
  double clearance(const RobotConfig& robot) const {
    double best = 1e9;
    for (const Segment& w : walls) {
      const double len = (w.b_map - w.a_map).norm();
      const int n = std::max(1, static_cast<int>(len / 0.02));
      for (int i = 0; i <= n; ++i) {
        const Vec2 q = pose.to_child(w.a_map + (w.b_map - w.a_map) * (double(i) / n));
        const double dx = std::max(std::abs(q.x()) - robot.length_m / 2, 0.0);
        const double dy = std::max(std::abs(q.y()) - robot.width_m / 2, 0.0);
        best = std::min(best, std::hypot(dx, dy));
      }
    }
    return best;
  }

  /// Runs for `seconds`: planning every `plan_period_s`, control at 20 Hz. Stops early when
  /// `until` returns true.
  template <typename Until>
  void run(Explorer& explorer, const Config& config, double seconds, double plan_period_s,
           Until until) {
    const double dt = 0.05;
    double next_plan = time_s;
    const double end = time_s + seconds;
    while (time_s < end) {
      if (time_s >= next_plan - 1e-9) {
        explorer.update(test::make_scan(walls, pose), pose, time_s);
        states.push_back(explorer.state());
        if (std::getenv("RB5_TEST_VERBOSE")) {
          const PlanResult& pl = explorer.last_plan();
          std::printf(
              "t %6.2f pose %6.2f %6.2f %5.2f state %-10s stuck %d fb %d straight %d "
              "new %.2f area %.1f cov %.2f\n",
              time_s, pose.x_m, pose.y_m, pose.yaw_rad, to_string(explorer.state()), pl.stuck,
              pl.fallback, pl.straight, explorer.output().new_area_m2,
              explorer.output().explored_area_m2, explorer.output().coverage);
        }
        next_plan += plan_period_s;
        if (until(explorer)) return;
      }
      const WheelCommand cmd = explorer.control(pose, time_s);
      Pose2 next = pose;
      next.x_m += cmd.linear_mps * std::cos(pose.yaw_rad) * dt;
      next.y_m += cmd.linear_mps * std::sin(pose.yaw_rad) * dt;
      next.yaw_rad = wrap_angle(pose.yaw_rad + cmd.angular_radps * dt);
      const Pose2 before = pose;
      pose = next;
      if (clearance(config.robot) <= 0.0) {
        ++collisions;
        pose = before;  // a collision stops the robot
      }
      time_s += dt;
    }
  }
  bool visited(ExplorerState s) const {
    return std::find(states.begin(), states.end(), s) != states.end();
  }
};

std::vector<Segment> corridor(double x0, double x1, double half_width) {
  return {{{x0, half_width}, {x1, half_width}},
          {{x0, -half_width}, {x1, -half_width}},
          {{x0, -half_width}, {x0, half_width}}};
}

TEST(Explorer, StraightCorridorGivesAStraightLineAndDrivesAlongIt) {
  const Config config;
  Explorer explorer(config);
  World world;
  world.walls = corridor(-2.0, 40.0, 1.2);
  world.run(explorer, config, 30.0, 0.5, [](const Explorer&) { return false; });
  ASSERT_FALSE(explorer.coverage_stack().empty());
  EXPECT_TRUE(std::holds_alternative<LinePath>(explorer.coverage_stack().front().phi));
  EXPECT_EQ(world.collisions, 0);
  EXPECT_GT(world.pose.x_m, 10.0);           // 0.5 m/s for 30 s, less the start
  EXPECT_LT(std::abs(world.pose.y_m), 0.3);  // stays in the middle
  EXPECT_EQ(explorer.state(), ExplorerState::kExploring);
  EXPECT_GT(explorer.explored().explored_area_m2(), 20.0);
  // One coverage entry per planning step with a phi.
  EXPECT_GE(explorer.coverage_stack().size(), 50u);
}

// A dead end whose only way on is a slot narrower than the planner's clearance (the SPEC's
// tunnel entrance): the robot drives up, recovers (turns, backs off), then asks for help.
std::vector<Segment> dead_end_with_slot() {
  auto walls = corridor(-3.0, 8.0, 1.2);
  const double slot = 0.85;  // > robot width 0.762, < 2 * (half width + margin) = 0.962
  walls.push_back({{8.0, 1.2}, {8.0, slot / 2}});
  walls.push_back({{8.0, -slot / 2}, {8.0, -1.2}});
  const auto room = test::box(8.0, -5.0, 20.0, 5.0);
  walls.insert(walls.end(), room.begin() + 1, room.end() - 1);  // right, top... of the far room
  walls.push_back({{8.0, 5.0}, {8.0, 1.2}});
  walls.push_back({{8.0, -1.2}, {8.0, -5.0}});
  walls.push_back({{8.0, -5.0}, {20.0, -5.0}});
  return walls;
}

TEST(Explorer, DeadEndIsStuckAfterRecoveryAndResumesAfterHandBack) {
  const Config config;
  Explorer explorer(config);
  World world;
  world.walls = dead_end_with_slot();
  world.run(explorer, config, 150.0, 0.5,
            [](const Explorer& e) { return e.state() == ExplorerState::kStuck; });
  ASSERT_EQ(explorer.state(), ExplorerState::kStuck);
  EXPECT_EQ(explorer.stuck_reason(), StuckReason::kNoFeasiblePath);
  EXPECT_TRUE(world.visited(ExplorerState::kRecovering));
  EXPECT_EQ(world.collisions, 0);
  EXPECT_GT(world.pose.x_m, 4.5);
  // Standing still while stuck.
  const WheelCommand still = explorer.control(world.pose, world.time_s + 0.05);
  EXPECT_EQ(still, WheelCommand{});

  // A person drives it through the slot and hands back: it explores the room beyond.
  explorer.take_manual();
  EXPECT_EQ(explorer.state(), ExplorerState::kManual);
  world.time_s += 30.0;
  world.pose = Pose2{9.5, 0.0, 0.0};
  explorer.hand_back();
  world.run(explorer, config, 10.0, 0.5, [](const Explorer&) { return false; });
  EXPECT_NE(explorer.state(), ExplorerState::kStuck);
  EXPECT_GT(world.pose.x_m, 11.0);
  EXPECT_EQ(world.collisions, 0);
}

// Facing a wall with nothing seen beside or behind it (just placed there): turning in place
// would sweep the corners over ground never seen, so it does not turn; when told to ignore
// unseen ground (explorer.unknown_blocks_sweep: false), its recovery turns in place.
TEST(Explorer, DoesNotTurnInPlaceOverGroundItHasNotSeen) {
  const auto in_place_turns = [](bool unknown_blocks_sweep) {
    Config config;
    config.explorer.unknown_blocks_sweep = unknown_blocks_sweep;
    Explorer explorer(config);
    World world;
    world.walls = test::box(-1.5, -1.5, 1.3, 1.5);  // the wall ahead 0.8 m from the bumper
    int turns = 0;
    for (int tick = 0; tick < 400; ++tick) {  // 20 s at 20 Hz, planning at 2 Hz
      const double t = 0.05 * tick;
      if (tick % 10 == 0) explorer.update(test::make_scan(world.walls, world.pose), world.pose, t);
      const WheelCommand c = explorer.control(world.pose, t);
      if (c.linear_mps == 0.0 && c.angular_radps != 0.0) ++turns;
      world.pose.yaw_rad = wrap_angle(world.pose.yaw_rad + c.angular_radps * 0.05);
      world.pose.x_m += c.linear_mps * std::cos(world.pose.yaw_rad) * 0.05;
      world.pose.y_m += c.linear_mps * std::sin(world.pose.yaw_rad) * 0.05;
    }
    return turns;
  };
  EXPECT_EQ(in_place_turns(true), 0);
  EXPECT_GT(in_place_turns(false), 20);
}

// A closed room ends done by itself, with main's blacklist (the default) and with the help
// memory (explorer.help_memory: done only once nothing in reach is left to look at).
TEST(Explorer, ClosedRoomEndsDone) {
  for (const bool help_memory : {false, true}) {
    Config config;
    config.explorer.help_memory = help_memory;
    Explorer explorer(config);
    World world;
    world.walls = test::box(-2.0, -2.0, 4.0, 2.0);
    world.run(explorer, config, 300.0, 0.5,
              [](const Explorer& e) { return e.state() == ExplorerState::kDone; });
    EXPECT_EQ(explorer.state(), ExplorerState::kDone)
        << "help_memory " << help_memory << ", stuck: " << to_string(explorer.output().help_cause)
        << " at t " << world.time_s;
    EXPECT_EQ(world.collisions, 0);
    EXPECT_GT(explorer.explored().explored_area_m2(), 0.6 * 6.0 * 4.0);
  }
}

TEST(Explorer, BoundaryCoverageEndsDone) {
  Config config;
  config.explorer.boundary_map = {{-1.0, -1.0}, {6.0, -1.0}, {6.0, 1.0}, {-1.0, 1.0}};
  config.explorer.done_coverage_fraction = 0.9;
  Explorer explorer(config);
  World world;
  world.walls = corridor(-2.0, 40.0, 1.2);
  world.run(explorer, config, 60.0, 0.5,
            [](const Explorer& e) { return e.state() == ExplorerState::kDone; });
  EXPECT_EQ(explorer.state(), ExplorerState::kDone);
  EXPECT_GE(explorer.output().coverage, 0.9);
  EXPECT_EQ(explorer.control(world.pose, world.time_s + 0.05), WheelCommand{});
}

TEST(Explorer, BlindFramesAreNotFreeAndLeadToStuck) {
  Config config;
  config.explorer.blind_frames_to_stuck = 3;
  Explorer explorer(config);
  test::SyntheticCamera blind;
  blind.blind = true;
  const Scan scan = test::make_scan({}, Pose2{}, blind);
  for (int i = 0; i < 3; ++i) {
    const ExplorerOutput& out = explorer.update(scan, Pose2{}, 0.5 * i);
    EXPECT_TRUE(out.blind);
    EXPECT_EQ(out.new_area_m2, 0.0);
    EXPECT_EQ(explorer.control(Pose2{}, 0.5 * i + 0.1), WheelCommand{});
  }
  EXPECT_EQ(explorer.state(), ExplorerState::kStuck);
  EXPECT_EQ(explorer.stuck_reason(), StuckReason::kBlind);
  // Free: only the cells under the robot (it stands there), none of the blind view.
  const ExploredGrid& grid = explorer.explored();
  std::size_t free_outside_footprint = 0;
  for (int iy = grid.touched_min().iy; iy <= grid.touched_max().iy; ++iy) {
    for (int ix = grid.touched_min().ix; ix <= grid.touched_max().ix; ++ix) {
      const Vec2 c = grid.centre_of(GridIndex{ix, iy});
      const bool under = std::abs(c.x()) <= 0.5 * config.robot.length_m &&
                         std::abs(c.y()) <= config.robot.half_width_m();
      if (grid.at(GridIndex{ix, iy}) == CellState::kFree && !under) ++free_outside_footprint;
    }
  }
  EXPECT_GT(grid.free_cells(), 0u);
  EXPECT_EQ(free_outside_footprint, 0u);
  // The camera sees again: exploring resumes.
  explorer.update(test::make_scan({}, Pose2{}), Pose2{}, 2.0);
  EXPECT_EQ(explorer.state(), ExplorerState::kExploring);
  EXPECT_GT(explorer.control(Pose2{}, 2.05).linear_mps, 0.0);
}

TEST(Explorer, NeverDrivesIntoASeenObstacle) {
  const Config config;
  Explorer explorer(config);
  // A post 2.5 m ahead, a little to the left: the plan goes round it.
  const std::vector<Segment> post = test::box(2.5, 0.0, 2.7, 0.2);
  explorer.update(test::make_scan(post, Pose2{}), Pose2{}, 0.0);
  ASSERT_EQ(explorer.state(), ExplorerState::kExploring);
  // Between planning steps the robot finds itself facing the post, 0.3 m from its front.
  const Pose2 facing{2.5 - 0.3 - 0.4955, 0.1, 0.0};
  const WheelCommand cmd = explorer.control(facing, 0.05);
  EXPECT_LE(cmd.linear_mps, 0.0);
  EXPECT_LT(explorer.last_control().obstacle_ahead_m, 0.4);
}

TEST(Explorer, PoseJumpStopsAndReplans) {
  const Config config;
  Explorer explorer(config);
  explorer.update(test::make_scan({}, Pose2{}), Pose2{}, 0.0);
  EXPECT_GT(explorer.control(Pose2{}, 0.05).linear_mps, 0.0);
  const Pose2 jumped{1.5, -0.8, 0.4};  // a loop closure moved the map pose
  EXPECT_EQ(explorer.control(jumped, 0.10), WheelCommand{});
  EXPECT_TRUE(explorer.last_control().pose_jump);
  EXPECT_EQ(explorer.control(jumped, 0.15), WheelCommand{});  // holds until re-planned
  explorer.update(test::make_scan({}, jumped), jumped, 0.5);
  EXPECT_GT(explorer.control(jumped, 0.55).linear_mps, 0.0);
  // The new phi is anchored at the new pose.
  EXPECT_NEAR(path_value(explorer.output().phi, jumped.position()), 0.0, 1e-9);
}

TEST(Explorer, BadInputGivesClearErrors) {
  const Config config;
  Explorer explorer(config);
  const Scan scan = test::make_scan({}, Pose2{});
  try {
    explorer.update(scan, Pose2{0.0, std::nan(""), 0.0}, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose_map"), std::string::npos) << e.what();
  }
  // control() stands still instead (explorer_stale_test.cpp).
  EXPECT_EQ(explorer.control(Pose2{0, 0, std::numeric_limits<double>::infinity()}, 0.0),
            WheelCommand{});
  explorer.update(scan, Pose2{}, 1.0);
  EXPECT_THROW(explorer.update(scan, Pose2{}, 0.5), std::invalid_argument);  // time backwards
  EXPECT_THROW(explorer.update(scan, Pose2{}, std::nan("")), std::invalid_argument);
  Config bad;
  bad.planning.safety_margin_m = -1.0;
  try {
    Explorer e(bad);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "planning.safety_margin_m");
  }
}

}  // namespace
}  // namespace rb5

namespace rb5 {
namespace {

// The whole chain from a D435-style depth image: perception -> planning -> control.
TEST(Explorer, DepthFrameOfACorridorGivesTheStraightLine) {
  const Config config;
  Explorer explorer(config);
  std::vector<std::uint16_t> depth;
  render_depth(SyntheticScene::corridor(1.2, 12.0, 1.0), config.camera, depth);
  const ExplorerOutput& out = explorer.update(depth_view(depth, config.camera), Pose2{}, 0.0);
  EXPECT_EQ(out.state, ExplorerState::kExploring);
  EXPECT_TRUE(out.new_phi);
  EXPECT_TRUE(std::holds_alternative<LinePath>(out.phi));
  EXPECT_GT(explorer.last_scan().obstacles.size(), 0u);  // the walls
  EXPECT_GT(explorer.control(Pose2{}, 0.05).linear_mps, 0.4);
}

TEST(Explorer, DepthFrameOfAWallAheadIsStuck) {
  const Config config;
  Explorer explorer(config);
  SyntheticScene scene;
  scene.boxes.push_back({Vec3(1.2, -3.0, 0.0), Vec3(1.3, 3.0, 1.0)});
  std::vector<std::uint16_t> depth;
  render_depth(scene, config.camera, depth);
  explorer.update(depth_view(depth, config.camera), Pose2{}, 0.0);
  EXPECT_TRUE(explorer.last_plan().stuck);
  EXPECT_EQ(explorer.state(), ExplorerState::kRecovering);
  EXPECT_LE(explorer.control(Pose2{}, 0.05).linear_mps, 0.0);
}

// An all-invalid frame (every pixel 0) is blind: no free space, no motion.
TEST(Explorer, AllInvalidDepthFrameIsBlind) {
  const Config config;
  Explorer explorer(config);
  const std::vector<std::uint16_t> depth(
      static_cast<std::size_t>(config.camera.intrinsics.width_px *
                               config.camera.intrinsics.height_px),
      0);
  const ExplorerOutput& out = explorer.update(depth_view(depth, config.camera), Pose2{}, 0.0);
  EXPECT_TRUE(out.blind);
  EXPECT_EQ(explorer.explored().free_cells(), 0u);
  EXPECT_EQ(explorer.control(Pose2{}, 0.05), WheelCommand{});
}

}  // namespace
}  // namespace rb5
