// Example 3: the Explorer in a loop: update() once per planning step (here 2 Hz) with a camera
// frame and the SLAM pose, control() once per control tick (20 Hz). Here the frame is a synthetic
// view of a straight corridor re-rendered from the robot's pose, and the robot moves exactly as
// commanded.
#include <cmath>
#include <cstdio>
#include <vector>

#include "config/config.hpp"
#include "explorer/explorer.hpp"
#include "perception/synthetic_scene.hpp"

int main() {
  rb5::Config config;
  // Optional: the bounded space Q as a polygon V in the map frame (exploration ends when covered).
  config.explorer.boundary_map = {{-1.0, -1.2}, {8.0, -1.2}, {8.0, 1.2}, {-1.0, 1.2}};
  rb5::Explorer explorer(config);

  rb5::Pose2 pose_map{0.0, 0.0, 0.0};
  std::vector<std::uint16_t> depth;
  double time_s = 0.0;
  for (int tick = 0; tick < 20 * 60 && explorer.state() != rb5::ExplorerState::kDone; ++tick) {
    if (tick % 10 == 0) {
      // The corridor walls at y = +-1.2 m in map, seen from the current pose (base_link scene).
      rb5::SyntheticScene scene;
      for (double side : {-1.0, 1.0}) {
        for (int k = 0; k < 40; ++k) {  // wall as 0.5 m blocks, placed in base_link
          const rb5::Vec2 c = pose_map.to_child({-2.0 + 0.5 * k, side * 1.25});
          scene.boxes.push_back(
              {rb5::Vec3(c.x() - 0.3, c.y() - 0.3, 0.0), rb5::Vec3(c.x() + 0.3, c.y() + 0.3, 1.0)});
        }
      }
      rb5::render_depth(scene, config.camera, depth);
      const rb5::ExplorerOutput& out =
          explorer.update(rb5::depth_view(depth, config.camera), pose_map, time_s);
      std::printf("t %5.1f s  x %5.2f m  state %-10s  coverage of V %5.1f %%\n", time_s,
                  pose_map.x_m, rb5::to_string(out.state), 100.0 * out.coverage);
    }
    const rb5::WheelCommand cmd = explorer.control(pose_map, time_s);
    pose_map.x_m += cmd.linear_mps * std::cos(pose_map.yaw_rad) * 0.05;
    pose_map.y_m += cmd.linear_mps * std::sin(pose_map.yaw_rad) * 0.05;
    pose_map.yaw_rad = rb5::wrap_angle(pose_map.yaw_rad + cmd.angular_radps * 0.05);
    time_s += 0.05;
  }
  std::printf("coverage stack: %zu entries <phi, t>\n", explorer.coverage_stack().size());
  return 0;
}
