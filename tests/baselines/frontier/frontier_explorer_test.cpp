// explore_lite's loop around the frontier search: the goal is the cheapest frontier's centroid,
// and a goal without progress for progress_timeout is blacklisted.
#include "baselines/frontier/frontier_explorer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace rb5::baselines {
namespace {

// A frame in a 2 m wide corridor along base_link x (walls at y = +-1 m), seen out to 2.5 m over
// +-40 deg: the walls are obstacle points, the rest free floor.
Scan corridor_view() {
  Scan scan;
  FreeSpaceProfile& f = scan.free_space;
  f.origin_base = Vec2(0.25, 0.0);
  const int bins = 160;
  f.bearing_min_rad = -deg_to_rad(40.0);
  f.bearing_step_rad = deg_to_rad(80.0) / bins;
  for (int k = 0; k < bins; ++k) {
    const double b = f.bearing_of(static_cast<std::size_t>(k));
    const double to_wall = std::abs(std::sin(b)) > 1e-9 ? 1.0 / std::abs(std::sin(b)) : 1e9;
    const double r = std::min(2.5, to_wall);
    f.range_m.push_back(r);
    f.observed.push_back(true);
    if (to_wall <= 2.5) {
      ScanPoint p{};
      p.point_base = f.origin_base + r * Vec2(std::cos(b), std::sin(b));
      p.bearing_rad = b;
      p.range_m = r;
      scan.points.push_back(p);
    }
  }
  scan.range_limit_m = 2.5;
  scan.nearest_ahead_m = std::numeric_limits<double>::infinity();
  return scan;
}

// Looking both ways along the corridor: a frontier at each far end (and around the robot).
void see_both_ways(FrontierExplorer& fe, const Scan& scan) {
  fe.update(scan, Pose2{0.0, 0.0, 3.14159265}, 0.0);
  fe.update(scan, Pose2{0.0, 0.0, 0.0}, 0.0);
}

TEST(FrontierExplorer, GoalIsTheCheapestCentroidAndTimesOutIntoTheBlacklist) {
  const Config core;
  FrontierExplorer fe(core, FrontierConfig{});
  const Pose2 pose{0.0, 0.0, 0.0};
  const Scan scan = corridor_view();
  // The robot never moves (nothing calls control()): no progress towards the goal.
  see_both_ways(fe, scan);
  ASSERT_TRUE(fe.has_goal());
  EXPECT_EQ(fe.state(), ExplorerState::kTravelling);
  const Vec2 first_goal = fe.goal_map();
  const auto frontiers =
      search_frontiers(cost_grid_from(fe.map(), pose.position()), pose.position(), pose.position(),
                       FrontierConfig{}.search);
  ASSERT_GE(frontiers.size(), 2u);
  EXPECT_NEAR((frontiers.front().centroid_map - first_goal).norm(), 0.0, 1e-9);
  double t = 0.0;
  for (; t <= 30.0; t += 0.5) fe.update(scan, pose, t);
  EXPECT_TRUE(fe.blacklist().empty()) << "blacklisted before the 30 s progress timeout";
  for (; t <= 34.0; t += 0.5) fe.update(scan, pose, t);
  ASSERT_EQ(fe.blacklist().size(), 1u);
  EXPECT_NEAR((fe.blacklist().front() - first_goal).norm(), 0.0, 1e-9);
  // The next goal is another frontier, more than 5 cells from the blacklisted one.
  ASSERT_TRUE(fe.has_goal());
  const Vec2 d = fe.goal_map() - first_goal;
  EXPECT_TRUE(std::abs(d.x()) >= 5 * fe.map().cell_m() || std::abs(d.y()) >= 5 * fe.map().cell_m());
}

TEST(FrontierExplorer, StopsWhenEveryFrontierIsBlacklisted) {
  const Config core;
  FrontierConfig config;
  config.progress_timeout_s = 1.0;
  FrontierExplorer fe(core, config);
  const Pose2 pose{0.0, 0.0, 0.0};
  const Scan scan = corridor_view();
  see_both_ways(fe, scan);
  for (double t = 0.0; t < 600.0 && fe.state() != ExplorerState::kDone; t += 0.5) {
    fe.update(scan, pose, t);
  }
  EXPECT_EQ(fe.state(), ExplorerState::kDone);
  // Every frontier found from here was tried and given up, one per timeout.
  const auto frontiers = search_frontiers(cost_grid_from(fe.map(), pose.position()),
                                          pose.position(), pose.position(), config.search);
  EXPECT_EQ(fe.blacklist().size(), frontiers.size());
  EXPECT_GE(fe.blacklist().size(), 2u);
  EXPECT_FALSE(fe.has_goal());
}

// Ticks the explorer at 20 Hz from `pose` with a frame every 0.5 s, integrating its commands;
// returns the counter-clockwise turn done in place.
double drive(FrontierExplorer& fe, const Scan& scan, Pose2& pose, double from_s, double to_s) {
  double turned = 0.0;
  int k = 0;
  for (double t = from_s; t < to_s; t += 0.05, ++k) {
    if (k % 10 == 0) fe.update(scan, pose, t);
    const WheelCommand c = fe.control(pose, t);
    if (c.linear_mps == 0.0 && c.angular_radps > 0.0) turned += c.angular_radps * 0.05;
    pose = Pose2{pose.x_m + c.linear_mps * 0.05 * std::cos(pose.yaw_rad),
                 pose.y_m + c.linear_mps * 0.05 * std::sin(pose.yaw_rad),
                 wrap_angle(pose.yaw_rad + c.angular_radps * 0.05)};
  }
  return turned;
}

TEST(FrontierExplorer, SpinVariantTurnsAFullTurnBeforeItsFirstGoal) {
  const Config core;
  FrontierConfig config;
  config.spin_at_goal = true;
  FrontierExplorer fe(core, config);
  EXPECT_STREQ(fe.name(), "frontier-spin");
  Pose2 pose{0.0, 0.0, 0.0};
  const Scan scan = corridor_view();
  fe.update(scan, pose, 0.0);
  EXPECT_FALSE(fe.has_goal()) << "no goal while it turns";
  const double turned = drive(fe, scan, pose, 0.0, 12.0);
  EXPECT_EQ(fe.spins(), 1);
  EXPECT_GT(turned, 2.0 * M_PI - 0.3);
  EXPECT_LT(turned, 2.0 * M_PI + 0.3);
  EXPECT_EQ(fe.goals_sent(), 1) << "explore_lite plans once the turn is done";
}

TEST(FrontierExplorer, NeverSeenGroundBesideTheRobotBlocksTurnsOnlyWhenAskedTo) {
  // At the start everything beside and behind the robot is unseen. move_base's local costmap
  // (track_unknown_space false) lets it turn there; rb5's unknown-cells rule does not.
  const Config core;
  for (const bool blocks : {false, true}) {
    FrontierConfig config;
    config.spin_at_goal = true;
    config.unknown_blocks_turns = blocks;
    FrontierExplorer fe(core, config);
    Pose2 pose{0.0, 0.0, 0.0};
    const double turned = drive(fe, corridor_view(), pose, 0.0, 12.0);
    if (blocks) {
      EXPECT_LT(turned, 0.2) << "the turn is refused at once";
    } else {
      EXPECT_GT(turned, 2.0 * M_PI - 0.3);
    }
  }
}

TEST(FrontierExplorer, RejectsABadConfiguration) {
  FrontierConfig config;
  config.planner_frequency_hz = 0.0;
  EXPECT_THROW(FrontierExplorer(Config{}, config), std::invalid_argument);
}

}  // namespace
}  // namespace rb5::baselines
