// Perception on synthetic scenes with known obstacles, gaps and drops (ground truth by
// construction). Default camera: D435 intrinsics, 0.45 m high, 0.25 m ahead, pitched 13 deg down.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "perception/depth_to_cloud.hpp"
#include "scene_fixture.hpp"

namespace rb5 {
namespace {

using testing::box;
using testing::expect_well_formed;
using testing::SceneRun;

// A bin's bearing -> its index.
std::size_t bin_at(const FreeSpaceProfile& fs, double bearing_rad) {
  return static_cast<std::size_t>(
      std::floor((bearing_rad - fs.bearing_min_rad) / fs.bearing_step_rad));
}

void expect_near(const Vec2& a, const Vec2& b, double tol, const char* what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": got (" << a.x() << ", " << a.y() << "), want ("
                                 << b.x() << ", " << b.y() << ")";
}

TEST(PerceptionScene, FlatFloorIsFreeAndObserved) {
  SceneRun r;
  Perception p(r.config, r.camera, r.robot);
  const Scan& s = r.run(p, SyntheticScene{});
  EXPECT_TRUE(s.points.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.negative_obstacles.empty());
  EXPECT_GT(s.valid_points, s.input_points / 4);
  // Free up to the range limit wherever the image shows the bottom of the height band that far;
  // in the bins at the image's bottom corners (bearings wider than the horizontal FOV) only as
  // far as it is in view there, never to the limit: a wall beyond could not be seen there.
  const std::vector<double> floor =
      testing::reference_floor_range(r.camera, s.free_space, 3.0, p.band_min_height_m());
  std::size_t corner_bins = 0;
  for (std::size_t k = 0; k < s.free_space.size(); ++k) {
    EXPECT_TRUE(s.free_space.observed[k]) << "bin " << k;
    EXPECT_NEAR(s.free_space.range_m[k], floor[k], 0.1) << "bin " << k;
    if (std::abs(s.free_space.bearing_of(k)) < deg_to_rad(40.0)) {
      EXPECT_DOUBLE_EQ(s.free_space.range_m[k], 3.0) << "bin " << k;
    }
    if (std::abs(s.free_space.bearing_of(k)) > deg_to_rad(46.0)) {
      ++corner_bins;
      EXPECT_LT(s.free_space.range_m[k], 1.5) << "bin " << k;
    }
  }
  EXPECT_GT(corner_bins, 4u);
  EXPECT_TRUE(std::isinf(s.nearest_ahead_m));
}

TEST(PerceptionScene, TwoBoxesWithAGapAndIgnoredLowAndHighObjects) {
  SceneRun r;
  SyntheticScene scene;
  scene.boxes = {box(2.0, 2.2, 0.5, 1.0, 0.0, 0.5),     // left box
                 box(2.0, 2.2, -1.0, -0.5, 0.0, 0.5),   // right box
                 box(2.0, 2.3, -0.2, 0.2, 0.0, 0.15)};  // in the gap, under the 0.19 m clearance
  Perception p(r.config, r.camera, r.robot);
  const Scan& s = r.run(p, scene);
  expect_well_formed(s, r.config.cluster_epsilon_m);
  ASSERT_EQ(s.obstacles.size(), 2U);
  const Obstacle& right = s.obstacles[0];
  const Obstacle& left = s.obstacles[1];
  // Angular extremes seen from the camera at (0.25, 0): front outer corners and back inner
  // corners (the inner side faces are visible). Bin quantisation along a grazing side face is
  // about 4 cm at 2 m.
  expect_near(right.right_vertex_base, Vec2(2.0, -1.0), 0.06, "right box, right vertex");
  expect_near(right.left_vertex_base, Vec2(2.2, -0.5), 0.06, "right box, left vertex");
  expect_near(left.right_vertex_base, Vec2(2.2, 0.5), 0.06, "left box, right vertex");
  expect_near(left.left_vertex_base, Vec2(2.0, 1.0), 0.06, "left box, left vertex");
  expect_near(right.nearest_vertex_base, Vec2(2.0, -0.5), 0.03, "right box, nearest vertex");
  EXPECT_NEAR(right.nearest_range_m, std::hypot(1.75, 0.5), 0.02);
  const double gap_m = (left.right_vertex_base - right.left_vertex_base).norm();
  EXPECT_NEAR(gap_m, 1.0, 0.05);
  // Through the gap the floor is seen and nothing blocks: free to the range limit.
  const std::size_t ahead = bin_at(s.free_space, 0.0);
  EXPECT_TRUE(s.free_space.observed[ahead]);
  EXPECT_DOUBLE_EQ(s.free_space.range_m[ahead], 3.0);
  // Behind a box, the profile ends at the box.
  const std::size_t at_left = bin_at(s.free_space, std::atan2(0.75, 1.75));
  EXPECT_NEAR(s.free_space.range_m[at_left], std::hypot(1.75, 0.75), 0.02);
  // The low box sits in the robot's corridor but is driven over.
  EXPECT_TRUE(std::isinf(s.nearest_ahead_m));
}

TEST(PerceptionScene, GapNarrowerThanEpsilonJoinsObstacles) {
  for (const double gap : {0.10, 0.30}) {
    SceneRun r;
    SyntheticScene scene;
    scene.boxes = {box(2.0, 2.2, gap / 2, 0.6, 0.0, 0.5), box(2.0, 2.2, -0.6, -gap / 2, 0.0, 0.5)};
    Perception p(r.config, r.camera, r.robot);
    const Scan& s = r.run(p, scene);
    expect_well_formed(s, r.config.cluster_epsilon_m);
    EXPECT_EQ(s.obstacles.size(), gap < r.config.cluster_epsilon_m ? 1U : 2U) << "gap " << gap;
    if (s.obstacles.size() == 2) {
      EXPECT_NEAR((s.obstacles[1].right_vertex_base - s.obstacles[0].left_vertex_base).norm(), gap,
                  0.03);
    }
  }
}

TEST(PerceptionScene, ObjectsAboveTheBandAreIgnored) {
  SceneRun r;
  r.camera.extrinsics.z_m = 1.0;  // level and high, so that the space above 1.3 m is in view
  r.camera.extrinsics.pitch_down_rad = 0.0;
  SyntheticScene scene;
  scene.boxes = {box(2.0, 2.2, -0.3, 0.3, 1.4, 2.0),  // overhead: under it the robot passes
                 box(2.0, 2.2, 0.8, 1.2, 1.0, 2.0)};  // hangs down into the band
  Perception p(r.config, r.camera, r.robot);
  const Scan& s = r.run(p, scene);
  expect_well_formed(s, r.config.cluster_epsilon_m);
  ASSERT_EQ(s.obstacles.size(), 1U);
  EXPECT_GT(s.obstacles[0].right_vertex_base.y(), 0.75);
  EXPECT_TRUE(std::isinf(s.nearest_ahead_m));
}

TEST(PerceptionScene, CorridorWithABoxAhead) {
  SceneRun r;
  SyntheticScene scene = SyntheticScene::corridor(1.0, 20.0, 2.0);
  Perception p(r.config, r.camera, r.robot);
  {
    const Scan& s = r.run(p, scene);
    expect_well_formed(s, r.config.cluster_epsilon_m);
    EXPECT_EQ(s.obstacles.size(), 2U);  // the two walls
    EXPECT_TRUE(std::isinf(s.nearest_ahead_m));
  }
  scene.boxes.push_back(box(2.0, 2.3, -0.2, 0.2, 0.0, 0.4));
  const Scan& s = r.run(p, scene);
  expect_well_formed(s, r.config.cluster_epsilon_m);
  ASSERT_EQ(s.obstacles.size(), 3U);
  EXPECT_NEAR(s.obstacles[1].nearest_range_m, 1.75, 0.02);
  EXPECT_NEAR(s.nearest_ahead_m, 2.0 - 0.5 * r.robot.length_m, 0.02);
  // The walls: every wall point is on y = +-1.
  for (std::size_t i = s.obstacles[0].first_index; i <= s.obstacles[0].last_index; ++i) {
    EXPECT_NEAR(s.points[i].point_base.y(), -1.0, 0.01);
  }
}

TEST(PerceptionScene, CloudInputGivesTheSameScanAsTheDepthImage) {
  SceneRun r;
  SyntheticScene scene = SyntheticScene::corridor(1.0, 20.0, 2.0);
  scene.boxes.push_back(box(1.5, 1.8, 0.1, 0.5, 0.0, 0.6));
  Perception from_depth(r.config, r.camera, r.robot);
  const Scan a = r.run(from_depth, scene);
  std::vector<float> xyz;
  const PointCloudView cloud = depth_to_cloud(depth_view(r.depth, r.camera), xyz);
  Perception from_cloud(r.config, r.camera, r.robot);
  const Scan& b = from_cloud.update(cloud);
  expect_well_formed(b, r.config.cluster_epsilon_m);
  EXPECT_EQ(a.valid_points, b.valid_points);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    expect_near(a.obstacles[i].right_vertex_base, b.obstacles[i].right_vertex_base, 0.03, "right");
    expect_near(a.obstacles[i].left_vertex_base, b.obstacles[i].left_vertex_base, 0.03, "left");
    EXPECT_NEAR(a.obstacles[i].nearest_range_m, b.obstacles[i].nearest_range_m, 0.01);
  }
  EXPECT_EQ(a.free_space.observed, b.free_space.observed);
}

TEST(PerceptionScene, YawedCameraSeesInItsDirection) {
  SceneRun r;
  r.camera.extrinsics.yaw_rad = deg_to_rad(30.0);
  SyntheticScene scene;
  // A box straight along the camera heading, 2 m away.
  const Vec2 c =
      Vec2(0.25, 0.0) + 2.0 * Vec2(std::cos(deg_to_rad(30.0)), std::sin(deg_to_rad(30.0)));
  scene.boxes = {box(c.x() - 0.1, c.x() + 0.1, c.y() - 0.1, c.y() + 0.1, 0.0, 0.5)};
  Perception p(r.config, r.camera, r.robot);
  const Scan& s = r.run(p, scene);
  ASSERT_EQ(s.obstacles.size(), 1U);
  expect_near(s.obstacles[0].nearest_vertex_base, c, 0.2, "box");
  const double mid =
      s.free_space.bearing_min_rad + 0.5 * s.free_space.bearing_step_rad * s.free_space.size();
  EXPECT_NEAR(mid, deg_to_rad(30.0), 1e-9);
  EXPECT_NEAR(s.points[0].bearing_rad, deg_to_rad(30.0), deg_to_rad(5.0));
}

TEST(PerceptionScene, DropAheadIsANegativeObstacle) {
  SceneRun r;
  SyntheticScene scene;
  scene.drop_start_x_m = 1.5;  // the floor ends 1.5 m ahead of the robot centre, 1 m drop
  scene.drop_depth_m = 1.0;
  Perception p(r.config, r.camera, r.robot);
  const Scan& s = r.run(p, scene);
  expect_well_formed(s, r.config.cluster_epsilon_m);
  ASSERT_FALSE(s.negative_obstacles.empty());
  // The drop edge is 1.25 m ahead of the camera; the nearest crossing is just past it.
  double nearest = std::numeric_limits<double>::infinity();
  double covered_rad = 0.0;
  for (const NegativeObstacle& n : s.negative_obstacles) {
    nearest = std::min(nearest, n.range_m);
    covered_rad += n.bearing_max_rad - n.bearing_min_rad;
  }
  EXPECT_NEAR(nearest, 1.25, 0.05);
  EXPECT_GT(covered_rad, deg_to_rad(60.0));  // straight across the view
  EXPECT_NEAR(s.nearest_ahead_m, 1.5 - 0.5 * r.robot.length_m, 0.05);
  const std::size_t ahead = bin_at(s.free_space, 0.0);
  EXPECT_NEAR(s.free_space.range_m[ahead], 1.25, 0.05);
  ASSERT_FALSE(s.points.empty());
  EXPECT_TRUE(s.points[s.points.size() / 2].from_negative_obstacle);
  // The edge points are one continuous obstacle across the view.
  EXPECT_EQ(s.obstacles.size(), 1U);
}

TEST(PerceptionScene, NoisyFlatFloorGivesNoNegativeObstacle) {
  SceneRun r;
  Perception p(r.config, r.camera, r.robot);
  const Scan& s = r.run(p, SyntheticScene{}, /*noise=*/0.02);  // D435: < 2 % RMS at 2 m
  EXPECT_TRUE(s.negative_obstacles.empty());
  EXPECT_TRUE(s.points.empty());
}

// Random fields of boxes (seeded): the invariants hold and every point lies on a box (the floor
// never leaks in).
TEST(PerceptionScene, RandomBoxFieldsAreWellFormed) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(1.0, 2.8), uy(-1.5, 1.5), us(0.1, 0.5), uh(0.2, 1.0);
  SceneRun r;
  // Half resolution (320 x 240, the same field of view): 4x fewer rays to render per trial.
  r.camera.intrinsics = {320, 240, 336.9 / 2, 432.9 / 2, 159.5, 119.5};
  Perception p(r.config, r.camera, r.robot);
  for (int trial = 0; trial < 10; ++trial) {
    SyntheticScene scene;
    const int n = 1 + trial % 5;
    for (int i = 0; i < n; ++i) {
      const double x = ux(rng), y = uy(rng), sx = us(rng), sy = us(rng);
      scene.boxes.push_back(box(x, x + sx, y - sy / 2, y + sy / 2, 0.0, uh(rng)));
    }
    const Scan& s = r.run(p, scene);
    expect_well_formed(s, r.config.cluster_epsilon_m);
    for (const ScanPoint& pt : s.points) {
      bool on_a_box = false;
      for (const SyntheticBox& b : scene.boxes) {
        on_a_box |= pt.point_base.x() > b.min_base.x() - 0.02 &&
                    pt.point_base.x() < b.max_base.x() + 0.02 &&
                    pt.point_base.y() > b.min_base.y() - 0.02 &&
                    pt.point_base.y() < b.max_base.y() + 0.02;
      }
      EXPECT_TRUE(on_a_box) << "trial " << trial << ": point (" << pt.point_base.x() << ", "
                            << pt.point_base.y() << ") is on no box";
    }
  }
}

}  // namespace
}  // namespace rb5
