// The scripted operator drives through the tunnel entrance that the planner refuses.
#include "sim/scripted_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "perception/perception.hpp"
#include "planning/candidate_planner.hpp"
#include "sim/depth_camera.hpp"
#include "sim/skid_steer_robot.hpp"
#include "sim/world_loader.hpp"

namespace rb5::sim {
namespace {

TEST(ScriptedOperator, JoystickCommandsMapToTheRobotsLimits) {
  const RobotConfig robot;
  const WheelCommand w = to_wheel_command({50, -100}, robot);
  EXPECT_DOUBLE_EQ(w.linear_mps, -robot.max_speed_mps);
  EXPECT_DOUBLE_EQ(w.angular_radps, 0.5 * robot.max_turn_rate_radps);
  EXPECT_DOUBLE_EQ(to_wheel_command({300, 0}, robot).angular_radps, robot.max_turn_rate_radps);
}

TEST(ScriptedOperator, DrivesThroughTheConstrictionThePlannerRefuses) {
  const World world = load_world(std::string(RB5_SOURCE_DIR) + "/worlds/hallway-tunnel.yaml");
  const RobotConfig robot;
  const CollisionMap collision(world.grid, robot);
  const ReachableSpace reachable = compute_reachable_space(collision, world.start_map.position());
  const Pose2 before{26.1, 23.9, deg_to_rad(88.0)};  // 1.1 m before the constriction, facing it

  // The planner, on what the camera sees there, offers no way through (its margin rejects it).
  const CameraConfig camera_config;
  DepthCamera camera(camera_config, DepthNoiseConfig{}, 3);
  Perception perception(PerceptionConfig{}, camera_config, robot);
  CandidatePlanner planner(robot, PlanningConfig{});
  const PlanResult& plan =
      planner.update(perception.update(camera.render(world.grid, before)), before);
  ASSERT_FALSE(plan.candidates.empty());
  for (const Candidate& c : plan.candidates) {
    const Vec2 end_map = before.to_parent(c.end_base);
    if (end_map.y() > 25.9) {
      EXPECT_FALSE(c.feasible()) << "a candidate through, bearing " << c.bearing_rad;
    }
  }

  // The person: everything behind the robot has been seen; beyond the entrance has not.
  std::vector<std::uint8_t> seen(world.grid.size(), 0);
  for (int iy = 0; iy < world.grid.height; ++iy) {
    for (int ix = 0; ix < world.grid.width; ++ix) {
      if (world.grid.centre_of(ix, iy).y() < 25.0) seen[world.grid.index(ix, iy)] = 1;
    }
  }
  ScriptedOperator human(collision, reachable, OperatorConfig{});
  ASSERT_TRUE(human.begin(before, seen, 0.0));
  SkidSteerRobot body(collision, robot, SlipConfig{}, before, 11);
  double t = 0.0;
  while (!human.done() && t < 120.0) {
    const WheelCommand w = to_wheel_command(human.step(body.pose_map(), t), robot);
    for (int k = 0; k < 5; ++k) body.step(w, 0.01);
    t += 0.05;
  }
  EXPECT_TRUE(human.done());
  EXPECT_FALSE(human.gave_up());
  EXPECT_EQ(body.collisions(), 0);
  EXPECT_GT(body.pose_map().y_m - 0.5 * robot.length_m, 25.8)
      << "not fully through the constriction";
  EXPECT_LT(t, 60.0);
}

TEST(ScriptedOperator, NothingLeftToSeeMeansNoTakeOver) {
  const World world = load_world(std::string(RB5_SOURCE_DIR) + "/worlds/hallway-loop.yaml");
  const CollisionMap collision(world.grid, RobotConfig{});
  const ReachableSpace reachable = compute_reachable_space(collision, world.start_map.position());
  ScriptedOperator human(collision, reachable, OperatorConfig{});
  const std::vector<std::uint8_t> all_seen(world.grid.size(), 1);
  EXPECT_FALSE(human.begin(world.start_map, all_seen, 0.0));
  EXPECT_TRUE(human.done());
}

// willow_garage_full (0.1 m/px): the robot drove itself through a doorway whose centre lies
// 0.40 m from the jambs (8 cells: the robot's half width 0.381 m fits; the person's path
// margin, half width + 0.03 m, does not). Asked for help there, the person refused the doorway,
// found nothing unseen on this side and the run ended "nothing_left" at 6 % coverage. The person
// takes the robot out the way it came: a tight passage costs more, it is not refused.
TEST(ScriptedOperator, TakesTheRobotBackThroughADoorwayItOnlyJustFits) {
  HeightGrid grid;
  grid.resolution_m = 0.1;
  grid.origin_map = {0.0, 0.0};
  grid.resize(120, 60);  // 12 m x 6 m: two rooms split by a wall at x = 6 m
  const int wall_ix = 60, door_iy = 26, door_cells = 8;
  for (int iy = 0; iy < grid.height; ++iy) {
    if (iy < door_iy || iy >= door_iy + door_cells) grid.height_m[grid.index(wall_ix, iy)] = 2.0f;
  }
  const RobotConfig robot;
  const CollisionMap collision(grid, robot);
  const OperatorConfig config;
  const double door_clearance_m = collision.clearance_m(wall_ix, door_iy + door_cells / 2);
  ASSERT_GE(door_clearance_m, robot.half_width_m()) << "the robot must fit the doorway";
  ASSERT_LT(door_clearance_m, robot.half_width_m() + config.clearance_margin_m)
      << "the doorway must be tighter than the person's margin";
  const Pose2 start{3.0, 3.0, 0.0};
  const ReachableSpace reachable = compute_reachable_space(collision, start.position());
  ASSERT_TRUE(reachable.centre[grid.index(90, 30)]) << "the far room is reachable";
  std::vector<std::uint8_t> seen(grid.size(), 0);
  for (int iy = 0; iy < grid.height; ++iy) {
    for (int ix = 0; ix < wall_ix; ++ix) seen[grid.index(ix, iy)] = 1;
  }
  ScriptedOperator human(collision, reachable, config);
  ASSERT_TRUE(human.begin(start, seen, 0.0)) << "the person found nowhere to go";
  EXPECT_GT(human.path_map().back().x(), 6.0) << "the target is in the far room";
}

// intel_lab, where the person drove into a wall twice per run (issue 10): the robot stuck at
// (26.38, 26.77) facing -y with a wall close behind. Backing off was checked 0.8 s ahead and then
// held for 1 s unchecked. Each take-over from there must end without a contact.
TEST(ScriptedOperator, IntelLabStuckSpotTakeOversAreCollisionFree) {
  const std::string map = std::string(RB5_SHARED_DATA_DIR) + "/maps/intel_lab/map.yaml";
  if (!std::filesystem::exists(map)) GTEST_SKIP() << map << " is absent";
  const World world = load_world(map);
  const RobotConfig robot;
  const CollisionMap collision(world.grid, robot);
  const ReachableSpace reachable = compute_reachable_space(collision, world.start_map.position());
  int contacts = 0, takeovers = 0;
  for (const double yaw : {-1.6038, -1.55, -1.65}) {
    for (const double dy : {0.0, 0.03, 0.06}) {
      const Pose2 start{26.376, 26.765 + dy, yaw};
      if (collision.collides(start)) continue;
      std::vector<std::uint8_t> seen(world.grid.size(), 0);
      for (int iy = 0; iy < world.grid.height; ++iy) {
        for (int ix = 0; ix < world.grid.width; ++ix) {
          // Seen: everything within 6 m of the spot (the person heads further).
          if ((world.grid.centre_of(ix, iy) - start.position()).norm() < 6.0) {
            seen[world.grid.index(ix, iy)] = 1;
          }
        }
      }
      ScriptedOperator human(collision, reachable, OperatorConfig{});
      if (!human.begin(start, seen, 0.0)) continue;
      ++takeovers;
      SkidSteerRobot body(collision, robot, SlipConfig{}, start, 5);
      for (double t = 0.0; !human.done() && t < 40.0; t += 0.05) {
        const WheelCommand w = to_wheel_command(human.step(body.pose_map(), t), robot);
        for (int k = 0; k < 5; ++k) body.step(w, 0.01);
      }
      contacts += body.collisions();
    }
  }
  EXPECT_GT(takeovers, 3);
  EXPECT_EQ(contacts, 0);
}

// willow_garage_full with planner gap (issue 10's first full report, seed 1): the gap follower
// touched a wall at (22.12, 36.14) heading -109 deg and asked for help. No command kept the 2 cm
// margin there, so the person checked commands without it: straight ahead was fine for 15 cm,
// then a slight right turn that passed the check (poses 0.1 s apart) touched the wall in the
// body's first 10 ms, and from then on every such turn did (the person gave up after 180 s).
// Take-overs from the poses along that drive must end without a contact.
TEST(ScriptedOperator, WillowGarageTakeOversFromAWallContactAreCollisionFree) {
  const std::string map = std::string(RB5_SHARED_DATA_DIR) + "/maps/willow_garage_full/map.yaml";
  if (!std::filesystem::exists(map)) GTEST_SKIP() << map << " is absent";
  const World world = load_world(map);
  const RobotConfig robot;
  const CollisionMap collision(world.grid, robot);
  // The run started in this room (the then automatic start); its doorways are too tight for the
  // body (the coverage truth counts what the body fits), so the reachable space is the room's.
  const ReachableSpace reachable = compute_reachable_space(collision, {27.15, 29.95});
  int contacts = 0, takeovers = 0;
  // The true poses of that take-over (its start, on the way, where it touched).
  for (const Pose2 start : {Pose2{22.1179, 36.1401, -1.9105}, Pose2{22.0992, 36.0871, -1.9105},
                            Pose2{22.0684, 36.0002, -1.9105}}) {
    ASSERT_FALSE(collision.collides(start));
    for (const double seen_radius_m : {0.0, 4.0, 8.0}) {
      std::vector<std::uint8_t> seen(world.grid.size(), 0);
      for (int iy = 0; iy < world.grid.height; ++iy) {
        for (int ix = 0; ix < world.grid.width; ++ix) {
          if ((world.grid.centre_of(ix, iy) - start.position()).norm() < seen_radius_m) {
            seen[world.grid.index(ix, iy)] = 1;
          }
        }
      }
      for (const std::uint64_t slip_seed : {1u, 2u}) {
        ScriptedOperator human(collision, reachable, OperatorConfig{});
        if (!human.begin(start, seen, 0.0)) continue;
        ++takeovers;
        SkidSteerRobot body(collision, robot, SlipConfig{}, start, slip_seed);
        for (double t = 0.0; !human.done() && t < 60.0; t += 0.05) {
          const WheelCommand w = to_wheel_command(human.step(body.pose_map(), t), robot);
          for (int k = 0; k < 5; ++k) body.step(w, 0.01);
        }
        contacts += body.collisions();
      }
    }
  }
  EXPECT_GE(takeovers, 12);
  EXPECT_EQ(contacts, 0);
}

// Where the person gave up after 180 s of rocking the robot +-6 cm (main cfb4492, rb5, 2 Hz,
// seeds 1-3: 19 of 60 runs lost 180-720 s each to such take-overs): the robot wedged with no
// room to turn in place (intel_lab: a wall stub 3 cm off its flank; hallway-tunnel: the 0.9 m
// entrance, 0.5 m off its centre line), the wanted turn refused, and the escape alternating 1 s
// straight back and 1 s straight on. From each spot the person must get the robot out and on its
// way (not give up), without a contact.
struct StuckSpot {
  const char* map;
  Pose2 pose;
};

TEST(ScriptedOperator, WedgedSpotsFromRealRunsAreLeftWithoutGivingUp) {
  const StuckSpot spots[] = {
      {"intel_lab", {19.5046, 31.6325, 0.801022}},      // s3, 4 give-ups
      {"hallway-tunnel", {25.5956, 24.4271, -1.5716}},  // s3, 3 give-ups
  };
  for (const StuckSpot& spot : spots) {
    const std::string name = spot.map;
    const std::string map = name == "hallway-tunnel"
                                ? std::string(RB5_SOURCE_DIR) + "/worlds/hallway-tunnel.yaml"
                                : std::string(RB5_SHARED_DATA_DIR) + "/maps/" + name + "/map.yaml";
    if (!std::filesystem::exists(map)) continue;  // the shared maps are absent: the tunnel runs
    const World world = load_world(map);
    const RobotConfig robot;
    const CollisionMap collision(world.grid, robot);
    const ReachableSpace reachable = compute_reachable_space(collision, world.start_map.position());
    ASSERT_FALSE(collision.collides(spot.pose)) << spot.map;
    std::vector<std::uint8_t> seen(world.grid.size(), 0);
    for (int iy = 0; iy < world.grid.height; ++iy) {
      for (int ix = 0; ix < world.grid.width; ++ix) {
        if ((world.grid.centre_of(ix, iy) - spot.pose.position()).norm() < 3.0) {
          seen[world.grid.index(ix, iy)] = 1;
        }
      }
    }
    ScriptedOperator human(collision, reachable, OperatorConfig{});
    ASSERT_TRUE(human.begin(spot.pose, seen, 0.0)) << spot.map;
    SkidSteerRobot body(collision, robot, SlipConfig{}, spot.pose, 3);
    double t = 0.0;
    for (; !human.done() && t < 200.0; t += 0.05) {
      const WheelCommand w = to_wheel_command(human.step(body.pose_map(), t), robot);
      for (int k = 0; k < 5; ++k) body.step(w, 0.01);
    }
    const Pose2 end = body.pose_map();
    EXPECT_FALSE(human.gave_up()) << spot.map << ": ended at (" << end.x_m << ", " << end.y_m
                                  << ", " << end.yaw_rad << ") after " << t << " s, driven "
                                  << human.driven_m() << " m, target ("
                                  << human.path_map().back().x() << ", "
                                  << human.path_map().back().y() << ")";
    EXPECT_EQ(body.collisions(), 0) << spot.map;
  }
}

}  // namespace
}  // namespace rb5::sim
