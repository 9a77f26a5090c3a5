// move_base's goal state machine under the frontier baseline: planner patience, the default
// recoveries (two resets, two full turns in place) before ABORTED, controller patience.
#include "baselines/frontier/move_base.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config/config.hpp"

namespace rb5::baselines {
namespace {

constexpr double kTick = 0.05;    // control ticks, 20 Hz
constexpr int kTicksPerMap = 10;  // a map update every 0.5 s (2 Hz planning)

// A 6 m x 6 m free square around the origin at 0.05 m; unknown outside it.
ExploredGrid free_square() {
  ExploredGrid g(Vec2::Zero(), 20.0, 0.05);
  g.mark_footprint_free(Pose2{0.0, 0.0, 0.0}, 3.0, 3.0);
  return g;
}

Pose2 move(const Pose2& p, const WheelCommand& c, double dt) {
  return {p.x_m + c.linear_mps * dt * std::cos(p.yaw_rad),
          p.y_m + c.linear_mps * dt * std::sin(p.yaw_rad),
          wrap_angle(p.yaw_rad + c.angular_radps * dt)};
}

struct Drive {
  double t_s = 0.0;
  Pose2 pose{0.0, 0.0, 0.0};
  double turned_rad = 0.0;  // counter-clockwise turning commanded and done
  double end_s = -1.0;
};

// Ticks move_base until it finishes or `limit_s` passes.
Drive run(MoveBase& mb, const ExploredGrid& map, FootprintSafety& safety, double limit_s) {
  Drive r;
  for (int k = 0; r.t_s < limit_s; ++k, r.t_s += kTick) {
    if (k % kTicksPerMap == 0) mb.update(map, r.pose, r.t_s);
    const WheelCommand c = mb.control(r.pose, r.t_s, kTick, safety, map);
    if (c.angular_radps > 0.0 && c.linear_mps == 0.0) r.turned_rad += c.angular_radps * kTick;
    r.pose = move(r.pose, c, kTick);
    if (!mb.active()) {
      r.end_s = r.t_s;
      break;
    }
  }
  return r;
}

MoveBaseParams params_for(const Config& core) {
  MoveBaseParams p;
  p.path.inscribed_radius_m = core.robot.half_width_m();
  return p;
}

TEST(MoveBase, AGoalWithoutAPlanRunsTheDefaultRecoveriesThenAborts) {
  const Config core;
  MoveBase mb(params_for(core), core.robot, core.control);
  FootprintSafety safety(footprint_safety_params(core.robot, core.control, core.explorer));
  const ExploredGrid map = free_square();
  mb.send_goal(Vec2(40.0, 0.0), 0.0, 0.0);  // off the map: navfn has no plan
  EXPECT_EQ(mb.state(), MoveBaseState::kPlanning);
  const Drive r = run(mb, map, safety, 200.0);
  EXPECT_EQ(mb.state(), MoveBaseState::kAborted);
  // conservative_reset, rotate_recovery, aggressive_reset, rotate_recovery, each after 5 s of
  // failed planning, and 5 s more after the last.
  EXPECT_EQ(mb.recoveries_run(), 4);
  EXPECT_EQ(mb.rotations_run(), 2);
  EXPECT_GT(r.end_s, 5 * MoveBaseParams{}.planner_patience_s);
  // Both rotations are full turns (less rotate_recovery's tolerance) in free space.
  EXPECT_GT(r.turned_rad, 2.0 * (2.0 * M_PI - MoveBaseParams{}.rotate.tolerance_rad) - 0.1);
  EXPECT_LT(r.turned_rad, 2.0 * 2.0 * M_PI + 0.3);
}

TEST(MoveBase, WithoutRecoveriesAFailedPlanAbortsAfterThePlannerPatience) {
  const Config core;
  MoveBaseParams p = params_for(core);
  p.recovery_behavior_enabled = false;
  MoveBase mb(p, core.robot, core.control);
  FootprintSafety safety(footprint_safety_params(core.robot, core.control, core.explorer));
  mb.send_goal(Vec2(40.0, 0.0), 0.0, 0.0);
  const Drive r = run(mb, free_square(), safety, 100.0);
  EXPECT_EQ(mb.state(), MoveBaseState::kAborted);
  EXPECT_EQ(mb.rotations_run(), 0);
  EXPECT_NEAR(r.end_s, p.planner_patience_s, 0.6);
}

TEST(MoveBase, AReachableGoalAcrossUnknownIsPlannedAndReached) {
  // allow_unknown (navfn's default): the straight way through the unseen strip is taken.
  const Config core;
  MoveBase mb(params_for(core), core.robot, core.control);
  FootprintSafety safety(footprint_safety_params(core.robot, core.control, core.explorer));
  ExploredGrid map(Vec2::Zero(), 20.0, 0.05);
  map.mark_footprint_free(Pose2{-2.0, 0.0, 0.0}, 1.0, 1.0);
  map.mark_footprint_free(Pose2{2.0, 0.0, 0.0}, 1.0, 1.0);  // unknown in -1 < x < 1
  ASSERT_TRUE(MoveBaseParams{}.path.allow_unknown);
  mb.send_goal(Vec2(2.0, 0.0), 0.0, 0.0);
  Drive r;
  r.pose = Pose2{-2.0, 0.0, 0.0};
  for (int k = 0; r.t_s < 60.0 && mb.active(); ++k, r.t_s += kTick) {
    if (k % kTicksPerMap == 0) mb.update(map, r.pose, r.t_s);
    r.pose = move(r.pose, mb.control(r.pose, r.t_s, kTick, safety, map), kTick);
  }
  EXPECT_EQ(mb.state(), MoveBaseState::kSucceeded);
  EXPECT_LT((r.pose.position() - Vec2(2.0, 0.0)).norm(), 0.15);
  EXPECT_EQ(mb.recoveries_run(), 0);
}

TEST(MoveBase, ANeverValidControlRunsRecoveriesAfterTheControllerPatience) {
  // An obstacle point just ahead of the robot's front that the map does not hold: the plan
  // runs through it, the safety check cuts every command, and a turn in place would sweep a
  // corner into it (rotate_recovery stops at once).
  const Config core;
  MoveBase mb(params_for(core), core.robot, core.control);
  FootprintSafety safety(footprint_safety_params(core.robot, core.control, core.explorer));
  Scan scan;
  for (double y = -0.3; y <= 0.3; y += 0.05) {
    ScanPoint q{};
    q.point_base = Vec2(0.5 * core.robot.length_m + 0.1, y);
    scan.points.push_back(q);
  }
  safety.set_scan(scan, Pose2{0.0, 0.0, 0.0});
  mb.send_goal(Vec2(2.5, 0.0), 0.0, 0.0);
  const Drive r = run(mb, free_square(), safety, 200.0);
  EXPECT_EQ(mb.state(), MoveBaseState::kAborted);
  // 15 s without a valid control, then each recovery and the re-plan after it (one map update,
  // 0.5 s, apiece).
  EXPECT_GT(r.end_s, MoveBaseParams{}.controller_patience_s);
  EXPECT_LT(r.end_s, MoveBaseParams{}.controller_patience_s + 4 * 0.5 + 0.5);
  EXPECT_EQ(mb.recoveries_run(), 4);
  EXPECT_LT(r.turned_rad, 0.1) << "the refused rotations did not turn";
  EXPECT_LT(r.pose.x_m, 0.05) << "the robot did not drive into the point";
}

TEST(MoveBase, ANewGoalDuringARotationWaitsForItToEnd) {
  const Config core;
  MoveBase mb(params_for(core), core.robot, core.control);
  FootprintSafety safety(footprint_safety_params(core.robot, core.control, core.explorer));
  const ExploredGrid map = free_square();
  mb.send_goal(Vec2(40.0, 0.0), 0.0, 0.0);
  Drive r;
  int k = 0;
  for (; r.t_s < 60.0 && mb.rotations_run() == 0; ++k, r.t_s += kTick) {
    if (k % kTicksPerMap == 0) mb.update(map, r.pose, r.t_s);
    r.pose = move(r.pose, mb.control(r.pose, r.t_s, kTick, safety, map), kTick);
  }
  ASSERT_EQ(mb.state(), MoveBaseState::kClearing);
  mb.send_goal(Vec2(1.0, 1.0), 0.0, r.t_s);
  EXPECT_EQ(mb.state(), MoveBaseState::kClearing) << "still turning";
  EXPECT_NEAR(mb.goal_map().x(), 40.0, 1e-9);
  for (; r.t_s < 60.0 && mb.state() == MoveBaseState::kClearing; ++k, r.t_s += kTick) {
    r.pose = move(r.pose, mb.control(r.pose, r.t_s, kTick, safety, map), kTick);
  }
  EXPECT_EQ(mb.state(), MoveBaseState::kPlanning);
  EXPECT_NEAR((mb.goal_map() - Vec2(1.0, 1.0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(mb.current_recovery(), Recovery::kConservativeReset) << "a new goal starts over";
}

TEST(MoveBase, RejectsABadPatience) {
  const Config core;
  MoveBaseParams p = params_for(core);
  p.planner_patience_s = 0.0;
  EXPECT_THROW(MoveBase(p, core.robot, core.control), std::invalid_argument);
}

}  // namespace
}  // namespace rb5::baselines
