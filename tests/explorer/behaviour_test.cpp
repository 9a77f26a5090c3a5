// The explorer's behaviours alone: recover (turn, back off), approach (face a point) and travel
// (follow a grid path), each stepped by hand and checked for running / succeeded / failed.
#include <gtest/gtest.h>

#include <cmath>

#include "common/robot_config.hpp"
#include "control/control_config.hpp"
#include "control/path_controller.hpp"
#include "explorer/approach_behaviour.hpp"
#include "explorer/recover_behaviour.hpp"
#include "explorer/travel_behaviour.hpp"

namespace rb5 {
namespace {

TEST(RecoverBehaviour, TurnsAFullTurnThenBacksOffThenSucceeds) {
  RecoverBehaviour r({0.5, 1.0, 0.4, 0.15});
  r.start(-1.0);
  Pose2 pose{0.0, 0.0, 0.0};
  WheelCommand c = r.step(pose, 0.0);
  EXPECT_EQ(c, (WheelCommand{0.0, -0.5}));
  EXPECT_EQ(r.status(), BehaviourStatus::kRunning);
  c = r.step(pose, 0.6);
  EXPECT_EQ(c.linear_mps, 0.0);  // 0.6 of 1.0 rad: still turning
  c = r.step(pose, 0.6);         // 1.2 rad turned: back off
  EXPECT_EQ(c, (WheelCommand{-0.15, 0.0}));
  pose.x_m = -0.2;
  EXPECT_EQ(r.step(pose, 0.0), (WheelCommand{-0.15, 0.0}));
  EXPECT_EQ(r.status(), BehaviourStatus::kRunning);
  pose.x_m = -0.41;
  EXPECT_EQ(r.step(pose, 0.0), WheelCommand{});
  EXPECT_EQ(r.status(), BehaviourStatus::kSucceeded);
}

TEST(RecoverBehaviour, ARefusedTurnBacksOffAtOnceAndARefusedBackOffFails) {
  RecoverBehaviour r({0.5, 6.28, 0.4, 0.15});
  r.start(1.0);
  const Pose2 pose{1.0, 2.0, 0.0};
  EXPECT_EQ(r.step(pose, 0.0), (WheelCommand{0.0, 0.5}));
  r.refused(pose);
  EXPECT_EQ(r.status(), BehaviourStatus::kRunning);
  EXPECT_EQ(r.step(pose, 0.0), (WheelCommand{-0.15, 0.0}));
  r.refused(pose);
  EXPECT_EQ(r.status(), BehaviourStatus::kFailed);
  EXPECT_EQ(r.step(pose, 0.0), WheelCommand{});
  r.start(1.0);  // a new recovery starts afresh
  EXPECT_EQ(r.status(), BehaviourStatus::kRunning);
}

TEST(ApproachBehaviour, TurnsTowardsThePointAndSucceedsFacingIt) {
  ApproachBehaviour a({0.5, 0.3});
  a.start(Vec2(0.0, 3.0));  // to the left
  Pose2 pose{0.0, 0.0, 0.0};
  EXPECT_EQ(a.step(pose, false), (WheelCommand{0.0, 0.5}));
  EXPECT_EQ(a.status(), BehaviourStatus::kRunning);
  pose.yaw_rad = 1.4;
  EXPECT_EQ(a.step(pose, false), WheelCommand{});
  EXPECT_EQ(a.status(), BehaviourStatus::kSucceeded);
  a.start(Vec2(0.0, -3.0));  // to the right, but the turn is refused: the look ends
  pose.yaw_rad = 0.0;
  EXPECT_EQ(a.step(pose, true), WheelCommand{});
  EXPECT_EQ(a.status(), BehaviourStatus::kSucceeded);
}

class TravelTest : public ::testing::Test {
 protected:
  RobotConfig robot;
  ControlConfig control;
  PathController controller{robot, control};
  TravelParams params;
  // A straight path east, 0.5 m waypoints, to a frontier at (6, 0).
  std::vector<Vec2> path{{0.5, 0.0}, {1.0, 0.0}, {1.5, 0.0}, {2.0, 0.0},
                         {2.5, 0.0}, {3.0, 0.0}, {3.5, 0.0}, {4.0, 0.0}};
};

TEST_F(TravelTest, DrivesAlongThePathAndFacesTheFrontierWhenNear) {
  TravelBehaviour t(params);
  t.start(path, Vec2(6.0, 0.0), false, Vec2::Zero(), Pose2{0, 0, 0}, 0.0);
  EXPECT_EQ(t.status(), BehaviourStatus::kRunning);
  const WheelCommand c = t.step(Pose2{0, 0, 0}, 0.0, 0.05, 10.0, controller);
  EXPECT_GT(c.linear_mps, 0.0);
  // 1.5 m from the frontier, facing away: turns in place towards it, then has arrived.
  const WheelCommand turn = t.step(Pose2{4.5, 0.0, 3.0}, 1.0, 0.05, 10.0, controller);
  EXPECT_EQ(turn.linear_mps, 0.0);
  EXPECT_NE(turn.angular_radps, 0.0);
  EXPECT_EQ(t.status(), BehaviourStatus::kRunning);
  t.step(Pose2{4.5, 0.0, 0.1}, 2.0, 0.05, 10.0, controller);
  EXPECT_EQ(t.status(), BehaviourStatus::kSucceeded);
  EXPECT_TRUE(t.facing());
}

TEST_F(TravelTest, NoProgressFails) {
  TravelBehaviour t(params);
  t.start(path, Vec2(6.0, 0.0), false, Vec2::Zero(), Pose2{0, 0, 0}, 0.0);
  for (double time = 0.0; time < params.progress_timeout_s - 0.5; time += 1.0) {
    t.step(Pose2{0.1, 0, 0}, time, 1.0, 10.0, controller);
  }
  EXPECT_EQ(t.status(), BehaviourStatus::kRunning);
  t.step(Pose2{0.1, 0, 0}, params.progress_timeout_s + 0.5, 1.0, 10.0, controller);
  EXPECT_EQ(t.status(), BehaviourStatus::kFailed);
  EXPECT_TRUE(t.path_map().empty());
}

TEST_F(TravelTest, HeldByTheSafetyFilterTooLongFails) {
  TravelBehaviour t(params);
  t.start(path, Vec2(6.0, 0.0), false, Vec2::Zero(), Pose2{0, 0, 0}, 0.0);
  t.filtered(true, 1.0);
  t.filtered(true, 1.0 + params.safety_stop_timeout_s - 0.1);
  EXPECT_EQ(t.status(), BehaviourStatus::kRunning);
  t.filtered(false, 12.0);  // a tick that drives resets the wait
  t.filtered(true, 13.0);
  t.filtered(true, 13.0 + params.safety_stop_timeout_s - 0.1);
  EXPECT_EQ(t.status(), BehaviourStatus::kRunning);
  t.filtered(true, 13.0 + params.safety_stop_timeout_s + 0.1);
  EXPECT_EQ(t.status(), BehaviourStatus::kFailed);
}

TEST_F(TravelTest, ApproachFacesTheFrontierAtThePathsEnd) {
  TravelBehaviour t(params);
  const std::vector<Vec2> short_path{{0.5, 0.0}};
  t.start(short_path, Vec2(0.5, 0.0), true, Vec2(0.5, 2.0), Pose2{0, 0, 0}, 0.0);
  EXPECT_TRUE(t.approaching());
  // At the approach cell: turn left to face the frontier north of it.
  const WheelCommand turn = t.step(Pose2{0.45, 0.0, 0.0}, 1.0, 0.05, 10.0, controller);
  EXPECT_EQ(turn, (WheelCommand{0.0, params.face.turn_rate_radps}));
  EXPECT_FALSE(t.facing());
  // The filter refuses that turn for longer than refused_turn_s: the look ends.
  t.filtered(true, 1.0);
  t.filtered(true, 1.0 + params.refused_turn_s + 0.1);
  t.step(Pose2{0.45, 0.0, 0.0}, 1.0 + params.refused_turn_s + 0.2, 0.05, 10.0, controller);
  EXPECT_TRUE(t.facing());
  EXPECT_EQ(t.status(), BehaviourStatus::kSucceeded);
}

TEST_F(TravelTest, PathFollowsASlamCorrection) {
  TravelBehaviour t(params);
  t.start(path, Vec2(6.0, 0.0), false, Vec2::Zero(), Pose2{0, 0, 0}, 0.0);
  t.reanchor(Pose2{1.0, 2.0, 0.0});
  EXPECT_NEAR(t.path_map().front().x(), 1.5, 1e-12);
  EXPECT_NEAR(t.path_map().front().y(), 2.0, 1e-12);
}

}  // namespace
}  // namespace rb5
