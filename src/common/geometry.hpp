// Planar geometry shared by every stage. SI units, radians. Frames follow REP-103/105:
// `map` (SLAM, the paper's inertial O_W), `odom`, `base_link` (x forward, y left, z up, on the
// ground under the robot centre). A quantity's frame is in its name: `pose_map`, `point_base`.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace rb5 {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;

/// Wraps an angle to (-pi, pi].
inline double wrap_angle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

inline constexpr double deg_to_rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}
inline constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

/// A planar pose of a child frame in a parent frame: position [m] and heading [rad, CCW from the
/// parent's x axis]. `pose_map` is base_link in map.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  Vec2 position() const { return {x_m, y_m}; }
  Vec2 heading() const { return {std::cos(yaw_rad), std::sin(yaw_rad)}; }
  bool is_finite() const {
    return std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(yaw_rad);
  }

  /// A point given in this pose's (child) frame, expressed in the parent frame.
  Vec2 to_parent(const Vec2& point_child) const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    return {x_m + c * point_child.x() - s * point_child.y(),
            y_m + s * point_child.x() + c * point_child.y()};
  }
  /// A point given in the parent frame, expressed in this pose's (child) frame.
  Vec2 to_child(const Vec2& point_parent) const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    const double dx = point_parent.x() - x_m, dy = point_parent.y() - y_m;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  /// parent_T_child * child_T_other = parent_T_other.
  Pose2 compose(const Pose2& other) const {
    const Vec2 p = to_parent(other.position());
    return {p.x(), p.y(), wrap_angle(yaw_rad + other.yaw_rad)};
  }
  Pose2 inverse() const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    return {-(c * x_m + s * y_m), -(-s * x_m + c * y_m), wrap_angle(-yaw_rad)};
  }
};

}  // namespace rb5
