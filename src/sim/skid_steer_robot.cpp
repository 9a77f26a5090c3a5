#include "sim/skid_steer_robot.hpp"

#include <algorithm>
#include <cmath>

namespace rb5::sim {

SkidSteerRobot::SkidSteerRobot(const CollisionMap& collision, const RobotConfig& robot,
                               const SlipConfig& slip, const Pose2& start_map, std::uint64_t seed)
    : collision_(collision),
      robot_(robot),
      slip_(slip),
      pose_map_(start_map),
      turn_slip_(slip.turn_slip_mean),
      rng_(seed) {}

SkidSteerRobot::StepResult SkidSteerRobot::step(const WheelCommand& command, double dt_s) {
  StepResult result;
  if (!(dt_s > 0.0)) return result;
  slip_timer_s_ -= dt_s;
  if (slip_timer_s_ <= 0.0) {  // a new ground patch every second
    std::uniform_real_distribution<double> u(-slip_.turn_slip_jitter, slip_.turn_slip_jitter);
    turn_slip_ = std::clamp(slip_.turn_slip_mean + u(rng_), 0.0, 0.9);
    slip_timer_s_ = 1.0;
  }
  const double v_cmd =
      std::isfinite(command.linear_mps)
          ? std::clamp(command.linear_mps, -robot_.max_speed_mps, robot_.max_speed_mps)
          : 0.0;
  const double w_cmd = std::isfinite(command.angular_radps)
                           ? std::clamp(command.angular_radps, -robot_.max_turn_rate_radps,
                                        robot_.max_turn_rate_radps)
                           : 0.0;
  const double dv = robot_.max_accel_mps2 * dt_s;
  const double dw = robot_.max_turn_accel_radps2 * dt_s;
  linear_mps_ = std::clamp(v_cmd, linear_mps_ - dv, linear_mps_ + dv);
  angular_radps_ = std::clamp(w_cmd, angular_radps_ - dw, angular_radps_ + dw);

  const double v = linear_mps_ * (1.0 - slip_.linear_slip);
  const double w = angular_radps_ * (1.0 - turn_slip_);
  std::normal_distribution<double> creep(0.0, slip_.lateral_creep_m_per_rad * std::abs(w));
  const double lateral = creep(rng_);
  // Exact integration of the unicycle over the step (arc), plus the lateral creep.
  const double yaw0 = pose_map_.yaw_rad;
  const double dyaw = w * dt_s;
  Pose2 next = pose_map_;
  if (std::abs(dyaw) < 1e-9) {
    next.x_m += v * dt_s * std::cos(yaw0);
    next.y_m += v * dt_s * std::sin(yaw0);
  } else {
    const double r = v / w;
    next.x_m += r * (std::sin(yaw0 + dyaw) - std::sin(yaw0));
    next.y_m += -r * (std::cos(yaw0 + dyaw) - std::cos(yaw0));
  }
  next.x_m += -std::sin(yaw0) * lateral * dt_s;
  next.y_m += std::cos(yaw0) * lateral * dt_s;
  next.yaw_rad = wrap_angle(yaw0 + dyaw);

  if (collision_.collides(next)) {
    result.collided = true;
    if (!in_contact_) {
      ++collisions_;
      result.new_collision = true;
    }
    in_contact_ = true;
    contact_pose_map_ = pose_map_;
    linear_mps_ = 0.0;
    angular_radps_ = 0.0;
    return result;
  }
  // One contact lasts until the robot has moved clear of where it hit (5 cm or 0.1 rad).
  if (in_contact_ && ((next.position() - contact_pose_map_.position()).norm() >= 0.05 ||
                      std::abs(wrap_angle(next.yaw_rad - contact_pose_map_.yaw_rad)) >= 0.1)) {
    in_contact_ = false;
  }
  result.distance_m = (next.position() - pose_map_.position()).norm();
  pose_map_ = next;
  return result;
}

}  // namespace rb5::sim
