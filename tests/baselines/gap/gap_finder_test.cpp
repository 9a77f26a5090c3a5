// The authors' gap choice and bang-bang joystick commands on hand-made point sets.
#include "baselines/gap/gap_finder.hpp"

#include <gtest/gtest.h>

#include "baselines/gap/gap_follower.hpp"
#include "config/config.hpp"

namespace rb5::baselines {
namespace {

const GapConfig kConfig;

TEST(GapFinder, NothingSeenIsTheGapBetweenTheSentinels) {
  const Gap g = find_gap({}, kConfig);
  EXPECT_DOUBLE_EQ(g.width_m, 1.6);
  EXPECT_DOUBLE_EQ(g.left_end.lateral_m, -0.8);
  EXPECT_DOUBLE_EQ(g.right_end.lateral_m, 0.8);
  EXPECT_DOUBLE_EQ(g.middle.lateral_m, 0.0);
  EXPECT_DOUBLE_EQ(g.middle.forward_m, 0.894);
  EXPECT_FALSE(g.warning);
}

TEST(GapFinder, LargestLateralDifferenceBetweenSortedNeighbours) {
  // Unsorted on purpose; sorted with the sentinels: -0.8 -0.5 -0.3 | 0.25 0.3 0.8.
  const Gap g = find_gap({{0.3, 1.0}, {-0.3, 0.6}, {0.25, 1.1}, {-0.5, 0.7}}, kConfig);
  EXPECT_NEAR(g.width_m, 0.55, 1e-12);
  EXPECT_DOUBLE_EQ(g.left_end.lateral_m, -0.3);
  EXPECT_DOUBLE_EQ(g.right_end.lateral_m, 0.25);
  EXPECT_NEAR(g.middle.lateral_m, -0.025, 1e-12);
  EXPECT_NEAR(g.middle.forward_m, 0.85, 1e-12);  // the ends' mean depth, not the sentinels'
}

TEST(GapFinder, DepthDifferenceDoesNotMakeAGap) {
  // Two points at the same lateral x but far apart in depth: the x difference is what counts.
  const Gap g = find_gap({{0.0, 0.3}, {0.0, 1.1}, {0.6, 0.5}}, kConfig);
  EXPECT_NEAR(g.width_m, 0.8, 1e-12);  // -0.8 .. 0.0
  EXPECT_NEAR(g.middle.lateral_m, -0.4, 1e-12);
  EXPECT_NEAR(g.middle.forward_m, 0.5 * (0.894 + 0.3), 1e-12);  // the nearer of the two
}

TEST(GapFinder, WarnsUnderFortyCentimetres) {
  const Gap narrow = find_gap({{-0.5, 1.0}, {-0.15, 1.0}, {0.2, 1.0}, {0.5, 1.0}}, kConfig);
  EXPECT_NEAR(narrow.width_m, 0.35, 1e-12);
  EXPECT_TRUE(narrow.warning);
  const Gap wide = find_gap({{-0.4, 1.0}, {0.05, 1.0}, {0.45, 1.0}}, kConfig);
  EXPECT_NEAR(wide.width_m, 0.45, 1e-12);
  EXPECT_FALSE(wide.warning);
}

TEST(GapFinder, ScanPointsBeyondTheRangeAreDropped) {
  Scan scan;
  scan.free_space.origin_base = Vec2(0.25, 0.0);
  ScanPoint near{}, far{};
  near.point_base = Vec2(1.25, 0.3);  // 1.0 m ahead of the camera, 0.3 m left
  far.point_base = Vec2(1.55, -0.2);  // 1.3 m ahead: dropped
  scan.points = {near, far};
  const auto pts = gap_points(scan, kConfig);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_DOUBLE_EQ(pts[0].lateral_m, -0.3);  // their x is to the right
  EXPECT_DOUBLE_EQ(pts[0].forward_m, 1.0);
}

TEST(GapFinder, BangBangThresholdsAtTwoAndTenDegrees) {
  EXPECT_EQ(bang_bang(deg_to_rad(1.0), kConfig), (JoystickPercent{0, 100}));
  EXPECT_EQ(bang_bang(deg_to_rad(-1.9), kConfig), (JoystickPercent{0, 100}));
  EXPECT_EQ(bang_bang(deg_to_rad(2.5), kConfig), (JoystickPercent{100, 100}));
  EXPECT_EQ(bang_bang(deg_to_rad(-9.5), kConfig), (JoystickPercent{-100, 100}));
  EXPECT_EQ(bang_bang(deg_to_rad(10.5), kConfig), (JoystickPercent{100, 0}));
  EXPECT_EQ(bang_bang(deg_to_rad(-45.0), kConfig), (JoystickPercent{-100, 0}));
}

TEST(GapFollower, SteersForTheGapMiddle) {
  const Config core;
  GapFollower gf(core, GapConfig{});
  Scan scan;
  scan.free_space.origin_base = Vec2(0.25, 0.0);
  scan.free_space.bearing_min_rad = -0.7;
  scan.free_space.bearing_step_rad = 0.1;
  scan.free_space.range_m.assign(14, 3.0);
  scan.free_space.observed.assign(14, true);
  scan.range_limit_m = 3.0;
  // A wall on the right half ahead: the gap is on the left.
  for (double y = -0.8; y <= 0.05; y += 0.05) {
    ScanPoint p{};
    p.point_base = Vec2(1.15, y);
    scan.points.push_back(p);
  }
  const Pose2 pose{2.0, 1.0, 0.0};
  gf.update(scan, pose, 0.0);
  EXPECT_GT(gf.last_gap().width_m, 0.7);
  EXPECT_GT(gf.target_map().y(), pose.y_m + 0.3);  // left of the robot
  gf.control(pose, 0.0);
  // About 20 deg to the left: turn in place, left (what rb5's safety check then lets through
  // depends on what was seen beside the robot).
  EXPECT_EQ(gf.last_joystick(), (JoystickPercent{100, 0}));
  EXPECT_EQ(gf.state(), ExplorerState::kExploring);
}

TEST(GapFollower, RejectsTimeGoingBackwards) {
  GapFollower gf(Config{}, GapConfig{});
  Scan scan;
  gf.update(scan, Pose2{0.0, 0.0, 0.0}, 2.0);
  EXPECT_THROW(gf.update(scan, Pose2{0.0, 0.0, 0.0}, 1.0), std::invalid_argument);
}

TEST(GapFollower, RejectsABadConfiguration) {
  GapConfig config;
  config.turn_only_deg = 1.0;  // below straight_deg
  EXPECT_THROW(GapFollower(Config{}, config), std::invalid_argument);
}

}  // namespace
}  // namespace rb5::baselines
