// The explorer's state as messages: the grid's cells and placement, sampled paths on phi's zero
// level set, the comparison text.
#include "ros/explorer_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config/config.hpp"
#include "path/path_function.hpp"

namespace rb5::ros1 {
namespace {

TEST(ExplorerMessages, SampledPathsLieOnTheZeroLevelSet) {
  CubicPath cubic;
  cubic.origin_map = {1.0, 2.0, 0.7};
  cubic.a = 0.02;
  cubic.b = -0.1;
  cubic.x_end_m = 3.0;
  const std::vector<PathFunction> phis = {LinePath{Vec2(1.0, -1.0), 0.3},
                                          CirclePath{Vec2(0.5, 0.5), 2.0}, cubic};
  for (const PathFunction& phi : phis) {
    const auto points = sample_path(phi, 5.0, 20);
    ASSERT_EQ(points.size(), 20u);
    for (const Vec2& p : points) EXPECT_NEAR(path_value(phi, p), 0.0, 1e-9) << describe(phi);
  }
  EXPECT_EQ(describe(LinePath{Vec2(1.0, -1.0), 0.3}), "line 1 -1 0.3");
  EXPECT_EQ(describe(cubic), "cubic 1 2 0.7 0.02 -0.1 0 0 3");
}

TEST(ExplorerMessages, OccupancyGridHoldsTheTouchedCellsInPlace) {
  Config config;
  Explorer explorer(config);
  // Before any frame: nothing touched, an empty grid (no crash).
  const auto empty = occupancy_grid(explorer.explored(), "map", ros::Time(1.0));
  EXPECT_EQ(empty.data.size(), std::size_t{empty.info.width} * empty.info.height);

  ExploredGrid grid(Vec2(0.0, 0.0), 4.0, 0.5);  // 8 x 8 cells, origin (-2, -2)
  const auto msg_none = occupancy_grid(grid, "map", ros::Time(1.0));
  EXPECT_EQ(msg_none.info.width, 0u);
  grid.mark_footprint_free(Pose2{1.25, -0.75, 0.0}, 0.2, 0.2);  // inside cell (6, 2)
  const auto msg = occupancy_grid(grid, "map", ros::Time(2.0));
  ASSERT_GT(msg.info.width, 0u);
  ASSERT_EQ(msg.data.size(), std::size_t{msg.info.width} * msg.info.height);
  EXPECT_FLOAT_EQ(msg.info.resolution, 0.5f);
  // The cell holding (1.25, -0.75) is free in the message at its own position.
  const double ox = msg.info.origin.position.x, oy = msg.info.origin.position.y;
  const int cx = static_cast<int>(std::floor((1.25 - ox) / 0.5));
  const int cy = static_cast<int>(std::floor((-0.75 - oy) / 0.5));
  ASSERT_GE(cx, 0);
  ASSERT_GE(cy, 0);
  EXPECT_EQ(msg.data[static_cast<std::size_t>(cy) * msg.info.width + static_cast<std::size_t>(cx)],
            0);
  for (auto v : msg.data) EXPECT_TRUE(v == 0 || v == -1 || v == 100);
}

TEST(ExplorerMessages, CoverageStackPathHasOnePosePerEntry) {
  std::vector<CoverageEntry> stack(3);
  stack[1].pose_map = {1.0, 2.0, 0.5};
  stack[1].time_s = 4.0;
  const auto path = coverage_stack_path(stack, "map", ros::Time(5.0));
  ASSERT_EQ(path.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(path.poses[1].pose.position.y, 2.0);
  EXPECT_DOUBLE_EQ(path.poses[1].header.stamp.toSec(), 4.0);
  EXPECT_EQ(path.header.frame_id, "map");
}

}  // namespace
}  // namespace rb5::ros1
