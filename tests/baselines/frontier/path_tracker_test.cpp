// The local planner stand-in under move_base: it follows a plan round a cut corner, and the goal
// is reached only within base_local_planner's xy tolerance, then at the goal heading.
#include "baselines/frontier/path_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config/config.hpp"

namespace rb5::baselines {
namespace {

// Unicycle kinematics for one tick.
Pose2 move(const Pose2& p, const WheelCommand& c, double dt) {
  return {p.x_m + c.linear_mps * dt * std::cos(p.yaw_rad),
          p.y_m + c.linear_mps * dt * std::sin(p.yaw_rad),
          wrap_angle(p.yaw_rad + c.angular_radps * dt)};
}

TEST(PathTracker, AGoalBehindWithinTheWaypointToleranceIsDrivenToNotReachedAtOnce) {
  // The old goal follower dropped every waypoint within 0.4 m and then counted the goal as
  // reached: a goal 0.28 m behind the robot was SUCCEEDED without moving.
  const Config core;
  PathTracker tracker(PathTrackerParams{}, core.robot, core.control);
  const Vec2 goal(-0.2, 0.2);
  tracker.set_plan({Vec2(0.0, 0.0), Vec2(-0.05, 0.05), Vec2(-0.1, 0.1), Vec2(-0.15, 0.15), goal},
                   goal, 0.0);
  Pose2 pose{0.0, 0.0, 0.0};
  const TrackerStep first = tracker.step(pose, 0.05);
  EXPECT_FALSE(first.reached);
  EXPECT_GT(std::abs(first.command.angular_radps), 0.1) << "turns towards the goal";
  bool reached = false;
  double t = 0.0;
  for (; t < 60.0 && !reached; t += 0.05) {
    const TrackerStep s = tracker.step(pose, 0.05);
    reached = s.reached;
    pose = move(pose, s.command, 0.05);
  }
  ASSERT_TRUE(reached) << "pose " << pose.x_m << ", " << pose.y_m << ", " << pose.yaw_rad;
  EXPECT_LE((pose.position() - goal).norm(), PathTrackerParams{}.xy_goal_tolerance_m + 0.03);
  EXPECT_LE(std::abs(pose.yaw_rad), PathTrackerParams{}.yaw_goal_tolerance_rad + 1e-9);
}

TEST(PathTracker, FollowsAnLShapedPlanToItsGoal) {
  const Config core;
  PathTracker tracker(PathTrackerParams{}, core.robot, core.control);
  std::vector<Vec2> plan;
  for (double x = 0.0; x <= 3.0; x += 0.05) plan.emplace_back(x, 0.0);
  for (double y = 0.05; y <= 2.0; y += 0.05) plan.emplace_back(3.0, y);
  tracker.set_plan(plan, plan.back(), M_PI / 2);
  Pose2 pose{0.0, 0.0, 0.0};
  double worst_m = 0.0;
  bool reached = false;
  for (double t = 0.0; t < 120.0 && !reached; t += 0.05) {
    const TrackerStep s = tracker.step(pose, 0.05);
    reached = s.reached;
    pose = move(pose, s.command, 0.05);
    // Distance from the L.
    const double dx = pose.x_m <= 3.0 ? std::abs(pose.y_m) : 1e9;
    const double dy = pose.y_m >= 0.0 ? std::abs(pose.x_m - 3.0) : 1e9;
    worst_m = std::max(worst_m, std::min(dx, dy));
  }
  ASSERT_TRUE(reached) << "pose " << pose.x_m << ", " << pose.y_m << ", " << pose.yaw_rad;
  EXPECT_LT(worst_m, 0.6) << "cuts the corner by less than the lookahead";
  EXPECT_NEAR(pose.yaw_rad, M_PI / 2, PathTrackerParams{}.yaw_goal_tolerance_rad + 1e-9);
}

TEST(PathTracker, RejectsABadTolerance) {
  const Config core;
  PathTrackerParams p;
  p.xy_goal_tolerance_m = 0.0;
  EXPECT_THROW(PathTracker(p, core.robot, core.control), std::invalid_argument);
}

}  // namespace
}  // namespace rb5::baselines
