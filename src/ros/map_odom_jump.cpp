#include "ros/map_odom_jump.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ros/param_range.hpp"

namespace rb5::ros1 {

void validate(const MapOdomJumpConfig& c) {
  check_param_range("rb5 ROS node", "loop_closure_jump_m", c.jump_m, 0.001, 100.0);
  check_param_range("rb5 ROS node", "loop_closure_jump_rad", c.jump_rad, 0.001, 3.14);
}

MapOdomJumpDetector::MapOdomJumpDetector(const MapOdomJumpConfig& config) : config_(config) {
  validate(config_);
}

std::optional<MapOdomJump> MapOdomJumpDetector::update(const Pose2& map_to_odom) {
  if (!map_to_odom.is_finite()) return std::nullopt;
  const std::optional<Pose2> last = last_;
  last_ = map_to_odom;
  if (!last) return std::nullopt;
  MapOdomJump jump;
  jump.translation_m = std::hypot(map_to_odom.x_m - last->x_m, map_to_odom.y_m - last->y_m);
  jump.rotation_rad = std::fabs(wrap_angle(map_to_odom.yaw_rad - last->yaw_rad));
  if (jump.translation_m > config_.jump_m || jump.rotation_rad > config_.jump_rad) return jump;
  return std::nullopt;
}

std::string describe(const MapOdomJump& jump) {
  char text[96];
  std::snprintf(text, sizeof text, "map -> odom jumped %.2f m, %.1f deg", jump.translation_m,
                rad_to_deg(jump.rotation_rad));
  return text;
}

}  // namespace rb5::ros1
