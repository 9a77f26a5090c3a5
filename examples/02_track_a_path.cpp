// Example 2: the guiding vector field of Eq. 4 and the tracking controller (Line 14).
// A unicycle starting 1 m off an Eq. 9 cubic converges onto it and follows it.
#include <cmath>
#include <cstdio>

#include "control/path_controller.hpp"
#include "path/path_factory.hpp"

int main() {
  const rb5::RobotConfig robot;
  rb5::PathController controller(robot, rb5::ControlConfig{});

  // A cubic from the map origin (heading +x) to (3, 1) m, arriving along the ray to its end.
  const rb5::Pose2 origin_map{0.0, 0.0, 0.0};
  const rb5::CubicPath phi = rb5::make_cubic(origin_map, {3.0, 1.0}, 1.0 / 3.0);
  controller.set_path(phi, origin_map.position(), origin_map.heading());  // picks s and k_e
  std::printf("s = %+.0f, k_e = %.2f\n", controller.direction_sign(), controller.k_e());

  rb5::Pose2 pose{0.0, -1.0, 0.0};  // 1 m to the right of the path's start
  const double dt_s = 0.05;         // 20 Hz control
  for (int tick = 0; tick <= 400; ++tick) {
    const rb5::PathControllerOutput& out = controller.update({pose, dt_s});
    if (tick % 50 == 0) {
      std::printf("t %5.2f s  pose (%5.2f, %5.2f)  phi %+.3f  v %.2f m/s  w %+.2f rad/s\n",
                  tick * dt_s, pose.x_m, pose.y_m, out.phi_value, out.command.linear_mps,
                  out.command.angular_radps);
    }
    pose.x_m += out.command.linear_mps * std::cos(pose.yaw_rad) * dt_s;
    pose.y_m += out.command.linear_mps * std::sin(pose.yaw_rad) * dt_s;
    pose.yaw_rad = rb5::wrap_angle(pose.yaw_rad + out.command.angular_radps * dt_s);
  }
  return 0;
}
