// The map's edge is one thing for everyone: beyond the grid is a wall to the camera, to the
// collision check (clearance and blocked cells), to the reachable space and to the coverage.
#include <gtest/gtest.h>

#include <cmath>

#include "common/robot_config.hpp"
#include "sim/collision_map.hpp"
#include "sim/depth_camera.hpp"
#include "sim/reachable_space.hpp"
#include "sim_scenes.hpp"

namespace rb5::sim {
namespace {

using testing::empty_grid;

TEST(MapEdge, BeyondTheGridIsAWall) {
  HeightGrid g = empty_grid(0.0, 0.0, 4.0, 3.0);
  g.outside_height_m = 2.5f;
  EXPECT_EQ(g.at(Vec2(2.0, 1.5)), 0.0f);
  EXPECT_EQ(g.at(Vec2(-0.01, 1.5)), 2.5f);
  EXPECT_EQ(g.at(Vec2(2.0, 3.01)), 2.5f);
}

TEST(MapEdge, ClearanceCountsTheEdge) {
  const HeightGrid g = empty_grid(0.0, 0.0, 4.0, 3.0);
  const RobotConfig robot;
  const CollisionMap collision(g, robot);
  // No wall in the grid: the clearance is the distance to the nearest cell beyond the edge.
  EXPECT_NEAR(collision.clearance_m(0, 10), 0.05, 1e-6);
  EXPECT_NEAR(collision.clearance_m(Vec2(2.0, 0.52)), 0.55, 1e-6);
  EXPECT_NEAR(collision.clearance_m(Vec2(3.86, 1.5)), 0.15, 1e-6);
  EXPECT_TRUE(collision.blocked(-1, 3));
  EXPECT_TRUE(collision.blocked(3, g.height));
  EXPECT_FALSE(collision.blocked(3, 3));
}

TEST(MapEdge, ReachableCentresKeepHalfTheWidthFromTheEdge) {
  const HeightGrid g = empty_grid(0.0, 0.0, 4.0, 3.0);
  const RobotConfig robot;
  const CollisionMap collision(g, robot);
  const ReachableSpace r = compute_reachable_space(collision, Vec2(2.0, 1.5));
  ASSERT_GT(r.centre_cells, 0u);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (!r.centre[g.index(ix, iy)]) continue;
      const Vec2 c = g.centre_of(ix, iy);
      const double to_edge = std::min({c.x(), 4.0 - c.x(), c.y(), 3.0 - c.y()});
      EXPECT_GE(to_edge + 0.5 * g.resolution_m, robot.half_width_m()) << ix << "," << iy;
    }
  }
}

TEST(MapEdge, TheCameraSeesTheEdgeAsAWall) {
  const HeightGrid g = empty_grid(-1.0, -3.0, 2.0, 3.0);  // the map ends 2 m ahead
  DepthCamera camera(CameraConfig{}, DepthNoiseConfig{}, 1);
  camera.set_noise_enabled(false);
  const DepthImageView view = camera.render(g, Pose2{0.0, 0.0, 0.0});
  // The centre bin's view is blocked at the edge: 2 m minus the camera's 0.25 m offset.
  const std::size_t mid = camera.bin_count() / 2;
  EXPECT_NEAR(camera.bin_block_range_m(mid), 2.0 - CameraConfig{}.extrinsics.x_m, 0.06);
  // The image's top-centre pixel sees a wall face there (depth well under the 10 m reach; it
  // was 0 = nothing, an open floor to the horizon, before).
  const int u = view.width_px / 2, v = 0;
  const double depth_m = view.data[v * view.width_px + u] * view.depth_scale_m;
  EXPECT_GT(depth_m, 1.0);
  EXPECT_LT(depth_m, 2.0);
}

}  // namespace
}  // namespace rb5::sim
