// The coverage truth: reachable free space that the camera can see from somewhere reachable.
#include <gtest/gtest.h>

#include <cmath>

#include "common/robot_config.hpp"
#include "sim/collision_map.hpp"
#include "sim/coverage_tracker.hpp"
#include "sim/reachable_space.hpp"
#include "sim_scenes.hpp"

namespace rb5::sim {
namespace {

using testing::add_box;
using testing::empty_grid;

TEST(CoverageTruth, TheBlindZoneOfTheD435) {
  const CameraConfig cam;
  // 0.45 m high, lowest row 13 + 28.95 deg below the horizontal: the floor from 0.50 m.
  EXPECT_NEAR(floor_blind_distance_m(cam),
              0.45 / std::tan(deg_to_rad(13.0) + std::atan(239.5 / 432.9)), 1e-9);
  EXPECT_NEAR(floor_blind_distance_m(cam), 0.50, 0.01);
  const ViewLimits v = camera_view_limits(cam, 3.0);
  EXPECT_NEAR(v.near_m, 0.75, 0.01);  // the camera sits 0.25 m ahead of the centre
  EXPECT_NEAR(v.far_m, 3.25, 1e-9);
}

// A room with walls 0.1 m thick around [0, w] x [0, h].
HeightGrid room(double w, double h) {
  HeightGrid g = empty_grid(-0.5, -0.5, w + 0.5, h + 0.5);
  add_box(g, -0.5, -0.5, w + 0.5, 0.0, 2.5);
  add_box(g, -0.5, h, w + 0.5, h + 0.5, 2.5);
  add_box(g, -0.5, -0.5, 0.0, h + 0.5, 2.5);
  add_box(g, w, -0.5, w + 0.5, h + 0.5, 2.5);
  return g;
}

TEST(CoverageTruth, InARoomEveryReachableCellIsVisible) {
  const HeightGrid g = room(6.0, 4.0);
  const CollisionMap collision(g, RobotConfig{});
  const ViewLimits view = camera_view_limits(CameraConfig{}, 3.0);
  const ReachableSpace all = compute_reachable_space(collision, {3.0, 2.0});
  const ReachableSpace seen = compute_reachable_space(collision, {3.0, 2.0}, {}, view);
  EXPECT_GT(all.free_cells, 8000u);
  EXPECT_EQ(seen.free_cells, all.free_cells);
  EXPECT_EQ(seen.blind_cells, 0u);
}

TEST(CoverageTruth, SpaceOnlyEverInTheBlindZoneIsNotCounted) {
  // A closet of 0.9 x 0.85 m: the footprint's centre fits (0.381 m from each wall) but every
  // floor cell is nearer than 0.75 m to every centre: the camera never sees its floor.
  const HeightGrid closet = room(0.9, 0.85);
  const CollisionMap collision(closet, RobotConfig{});
  const ViewLimits view = camera_view_limits(CameraConfig{}, 3.0);
  const ReachableSpace all = compute_reachable_space(collision, {0.45, 0.42});
  const ReachableSpace seen = compute_reachable_space(collision, {0.45, 0.42}, {}, view);
  ASSERT_GT(all.centre_cells, 0u);
  ASSERT_GT(all.free_cells, 200u);
  EXPECT_EQ(seen.free_cells, 0u);
  EXPECT_EQ(seen.blind_cells, all.free_cells);
  // 1.3 x 0.85 m: the far ends are seen from the centres at the other end (1.3 - 2 x 0.381 m
  // apart), the middle strip is not.
  const HeightGrid longer = room(1.3, 0.85);
  const CollisionMap c2(longer, RobotConfig{});
  const ReachableSpace all2 = compute_reachable_space(c2, {0.65, 0.42});
  const ReachableSpace seen2 = compute_reachable_space(c2, {0.65, 0.42}, {}, view);
  EXPECT_GT(seen2.free_cells, 0u);
  EXPECT_GT(seen2.blind_cells, 0u);
  EXPECT_EQ(seen2.free_cells + seen2.blind_cells, all2.free_cells);
  const GridIndex end = longer.cell_of({1.27, 0.42}), middle = longer.cell_of({0.65, 0.42});
  EXPECT_TRUE(seen2.free[longer.index(end.ix, end.iy)]);
  EXPECT_FALSE(seen2.free[longer.index(middle.ix, middle.iy)]);
}

// Two rooms joined by a straight corridor, on a 0.1 m grid (willow_garage's): the body counts a
// blocking cell as its square, so a corridor whose free cells span 0.7 m (jamb cell centres
// 0.8 m apart, 0.40 m from the middle: more than half the 0.762 m width, less than half of it
// plus half a cell) stops the body at every heading; 0.9 m of free cells lets it through.
TEST(CoverageTruth, ACorridorTheBodyCannotEnterDoesNotJoinTheRooms) {
  for (const double corridor_m : {0.7, 0.9}) {
    SCOPED_TRACE(corridor_m);
    HeightGrid g = empty_grid(0.0, 0.0, 10.0, 4.0, 0.1);
    add_box(g, 0.0, 0.0, 10.0, 4.0, 2.5);
    add_box(g, 0.1, 0.1, 3.9, 3.9, 0.0);               // room A
    add_box(g, 6.1, 0.1, 9.9, 3.9, 0.0);               // room B
    add_box(g, 3.9, 1.6, 6.1, 1.6 + corridor_m, 0.0);  // the corridor between them
    const CollisionMap collision(g, RobotConfig{});
    const ReachableSpace truth = compute_reachable_space(collision, {2.0, 2.0});
    const GridIndex b = g.cell_of({8.0, 2.0});
    const GridIndex mid = g.cell_of({5.0, 1.6 + 0.5 * corridor_m});
    const bool body_passes = corridor_m > 0.8;
    EXPECT_EQ(truth.centre[g.index(b.ix, b.iy)] != 0, body_passes);
    // The truth's verdict is the body's: in the corridor's middle, facing along it.
    const Pose2 along{g.centre_of(mid.ix, mid.iy).x(), g.centre_of(mid.ix, mid.iy).y(), 0.0};
    EXPECT_EQ(!collision.collides(along), body_passes);
    EXPECT_EQ(truth.centre[g.index(mid.ix, mid.iy)] != 0, body_passes);
  }
}

TEST(CoverageTruth, TheTrackerDoesNotMarkTheBlindZone) {
  World world;
  world.grid = room(6.0, 4.0);
  const CollisionMap collision(world.grid, RobotConfig{});
  const CameraConfig cam;
  const ReachableSpace reach =
      compute_reachable_space(collision, {3.0, 2.0}, {}, camera_view_limits(cam, 3.0));
  const double near_m = floor_blind_distance_m(cam);
  CoverageTracker tracker(world, reach, 3.0, near_m);
  DepthCamera camera(cam, DepthNoiseConfig{}, 1);
  camera.set_noise_enabled(false);
  camera.set_blocking_height(RobotConfig{}.clearance_m);
  const Pose2 pose{1.0, 2.0, 0.0};
  camera.render(world.grid, pose);
  tracker.observe(camera);
  const HeightGrid& g = world.grid;
  const GridIndex under = g.cell_of({1.25 + 0.2, 2.0});  // 0.2 m ahead of the camera
  const GridIndex ahead = g.cell_of({1.25 + 1.0, 2.0});  // 1 m ahead
  EXPECT_FALSE(tracker.seen()[g.index(under.ix, under.iy)]);
  EXPECT_TRUE(tracker.seen()[g.index(ahead.ix, ahead.iy)]);
}

}  // namespace
}  // namespace rb5::sim
