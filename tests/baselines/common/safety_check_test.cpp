// rb5's control-tick safety check as the baselines get it: a command that would bring the
// predicted footprint within the margin of a seen obstacle is cut to the nearest safe one.
#include "baselines/common/safety_check.hpp"

#include <gtest/gtest.h>

namespace rb5::baselines {
namespace {

// A wall of obstacle points across the path, `gap_m` ahead of the robot's front.
Scan wall_ahead(double gap_m) {
  const Config core;
  Scan scan;
  for (double y = -1.0; y <= 1.0; y += 0.05) {
    ScanPoint p{};
    p.point_base = Vec2(0.5 * core.robot.length_m + gap_m, y);
    scan.points.push_back(p);
  }
  return scan;
}

TEST(SafetyCheck, StopsBeforeAWallAheadAndLetsAFarOneBe) {
  const Config core;
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  const Pose2 pose{0.0, 0.0, 0.0};
  const WheelCommand forward{0.5, 0.0};
  SafetyCheck near_check(core);
  near_check.set_scan(wall_ahead(0.2), pose);  // 0.5 m/s x 0.6 s horizon = 0.3 m > 0.2 m
  const SafetyResult near = near_check.filter(forward, pose, grid);
  EXPECT_TRUE(near.stopped);
  EXPECT_LT(near.command.linear_mps, forward.linear_mps);
  SafetyCheck far_check(core);
  far_check.set_scan(wall_ahead(1.5), pose);
  const SafetyResult far = far_check.filter(forward, pose, grid);
  EXPECT_FALSE(far.stopped);
  EXPECT_EQ(far.command, forward);
}

TEST(SafetyCheck, RemembersOccupiedGridCellsNearby) {
  const Config core;
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  Scan scan = wall_ahead(0.2);
  scan.free_space.origin_base = Vec2(0.25, 0.0);
  scan.free_space.bearing_min_rad = -0.7;
  scan.free_space.bearing_step_rad = 0.1;
  scan.free_space.range_m.assign(14, 0.5);
  scan.free_space.observed.assign(14, true);
  scan.range_limit_m = 3.0;
  const Pose2 pose{0.0, 0.0, 0.0};
  grid.mark_scan(scan, pose);  // the wall's cells are occupied in the grid
  SafetyCheck check(core);
  check.set_scan(Scan{}, pose);  // the wall has left the view
  EXPECT_TRUE(check.filter({0.5, 0.0}, pose, grid).stopped);
}

}  // namespace
}  // namespace rb5::baselines
