// Perception::update() allocates nothing once constructed (depth and cloud input), counted by
// replacing the global operator new in this test program.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "common/allocation_counter.hpp"
#include "perception/depth_to_cloud.hpp"
#include "perception/perception.hpp"
#include "perception/synthetic_scene.hpp"

namespace rb5 {
namespace {

TEST(PerceptionAllocations, NoneAfterConstruction) {
  const CameraConfig camera;
  SyntheticScene scene = SyntheticScene::corridor(1.0, 20.0, 2.0);
  scene.boxes.push_back({Vec3(2.0, -0.3, 0.0), Vec3(2.3, 0.3, 0.5)});
  SyntheticScene drop;
  drop.drop_start_x_m = 1.5;
  std::vector<std::uint16_t> a, b;
  render_depth(scene, camera, a, 0.01, 3);
  render_depth(drop, camera, b);
  std::vector<float> xyz;
  const PointCloudView cloud = depth_to_cloud(depth_view(a, camera), xyz);
  Perception p(PerceptionConfig{}, camera, RobotConfig{});

  // One warm-up frame of each kind, then count.
  p.update(depth_view(a, camera));
  p.update(cloud);
  const auto count = [](auto&& f) {
    const long before = rb5::allocation_count();
    for (int i = 0; i < 5; ++i) f();
    return rb5::allocation_count() - before;
  };
  std::size_t seen = 0;
  EXPECT_EQ(count([&] { seen += p.update(depth_view(a, camera)).points.size(); }), 0)
      << "depth frame with obstacles";
  EXPECT_EQ(count([&] { seen += p.update(depth_view(b, camera)).negative_obstacles.size(); }), 0)
      << "depth frame with a drop";
  EXPECT_EQ(count([&] { seen += p.update(cloud).obstacles.size(); }), 0) << "xyz cloud";
  EXPECT_GT(seen, 0U);  // the frames did produce output
}

}  // namespace
}  // namespace rb5
