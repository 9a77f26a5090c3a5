// Tracking controller on the guiding vector field (Eq. 4, Algorithm 1 Line 14).
#include "control/path_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/guiding_vector_field.hpp"
#include "path/path_factory.hpp"

namespace rb5 {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("control.") + field + " = " + std::to_string(value) +
                                " is invalid: " + rule);
  }
}
bool in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

}  // namespace

void validate(const ControlConfig& c) {
  require(in(c.k_e_straight, 1e-6, 100.0), "k_e_straight", c.k_e_straight, "must be in (0, 100]");
  require(in(c.k_e_normal, 1e-6, 100.0), "k_e_normal", c.k_e_normal, "must be in (0, 100]");
  require(in(c.k_e_sharp, 1e-6, 100.0), "k_e_sharp", c.k_e_sharp, "must be in (0, 100]");
  require(in(c.curvature_straight_per_m, 0.0, 100.0), "curvature_straight_per_m",
          c.curvature_straight_per_m, "must be in [0, 100]");
  require(in(c.curvature_sharp_per_m, c.curvature_straight_per_m, 100.0), "curvature_sharp_per_m",
          c.curvature_sharp_per_m, "must be in [curvature_straight_per_m, 100]");
  require(in(c.heading_gain_per_s, 1e-6, 100.0), "heading_gain_per_s", c.heading_gain_per_s,
          "must be in (0, 100]");
  require(in(c.theta, 1e-6, 1e6), "theta", c.theta, "must be in (0, 1e6]");
  require(in(c.cruise_speed_mps, 0.0, 10.0), "cruise_speed_mps", c.cruise_speed_mps,
          "must be in [0, 10]");
  require(in(c.heading_stop_rad, 0.01, 3.1416), "heading_stop_rad", c.heading_stop_rad,
          "must be in [0.01, pi]");
  require(in(c.stop_distance_m, 0.0, 10.0), "stop_distance_m", c.stop_distance_m,
          "must be in [0, 10]");
  require(in(c.slow_distance_m, c.stop_distance_m + 1e-3, 50.0), "slow_distance_m",
          c.slow_distance_m, "must be in (stop_distance_m, 50]");
  require(in(c.track_width_m, 0.0, 10.0), "track_width_m", c.track_width_m, "must be in [0, 10]");
  require(in(c.footprint_margin_m, 0.0, 1.0), "footprint_margin_m", c.footprint_margin_m,
          "must be in [0, 1]");
  require(in(c.safety_horizon_s, 0.0, 10.0), "safety_horizon_s", c.safety_horizon_s,
          "must be in [0, 10]");
}

WheelCommand saturate_skid_steer(const WheelCommand& command, const RobotConfig& robot,
                                 double track_width_m) {
  WheelCommand out;
  out.angular_radps =
      std::clamp(command.angular_radps, -robot.max_turn_rate_radps, robot.max_turn_rate_radps);
  const double v_max =
      std::max(0.0, robot.max_speed_mps - std::abs(out.angular_radps) * 0.5 * track_width_m);
  out.linear_mps = std::clamp(command.linear_mps, -v_max, v_max);
  return out;
}

PathController::PathController(const RobotConfig& robot, const ControlConfig& config)
    : robot_(robot), config_(config) {
  validate(config_);
}

double PathController::k_e_for_curvature(double curvature_per_m) const {
  if (curvature_per_m < config_.curvature_straight_per_m) return config_.k_e_straight;
  if (curvature_per_m > config_.curvature_sharp_per_m) return config_.k_e_sharp;
  return config_.k_e_normal;
}

void PathController::set_path(const PathFunction& phi, const Vec2& p_map, const Vec2& heading_map) {
  set_path(phi, choose_direction_sign(phi, p_map, heading_map),
           k_e_for_curvature(max_path_curvature(phi)));
}

void PathController::set_path(const PathFunction& phi, double direction_sign, double k_e) {
  phi_ = phi;
  direction_sign_ = direction_sign >= 0.0 ? 1.0 : -1.0;
  k_e_ = k_e;
  has_path_ = true;
}

const PathControllerOutput& PathController::update(const PathControllerInput& in) {
  if (!in.pose_map.is_finite()) {
    throw std::invalid_argument("PathController::update: pose_map is not finite");
  }
  if (!std::isfinite(in.dt_s) || in.dt_s < 0.0) {
    throw std::invalid_argument("PathController::update: dt_s must be finite and >= 0");
  }
  output_ = PathControllerOutput{};
  if (!has_path_) return output_;

  const Vec2 p = in.pose_map.position();
  const Vec2 heading = in.pose_map.heading();
  Vec2 m = guiding_vector(phi_, p, direction_sign_, k_e_);  // Eq. 4
  double m_norm = m.norm();
  if (!(m_norm > 1e-9) || !m.allFinite()) {
    m = heading;  // a critical point of phi (e.g. a circle's centre): hold the heading
    m_norm = 1.0;
  }
  const Vec2 m_hat = m / m_norm;

  // Line 14: varphi_t = varphi_{t-1} + theta Delta phi(p_t), normalised to a direction.
  Vec2 varphi = varphi_map_ + config_.theta * m_hat;
  if (varphi_map_.isZero() || varphi.norm() < 1e-6) varphi = m_hat;
  varphi_map_ = varphi.normalized();

  const double desired_rad = std::atan2(varphi_map_.y(), varphi_map_.x());
  const double error_rad = wrap_angle(desired_rad - in.pose_map.yaw_rad);

  // Speed: less with heading error, less near an obstacle ahead, zero under stop_distance_m.
  const double heading_factor = std::max(0.0, 1.0 - std::abs(error_rad) / config_.heading_stop_rad);
  const double proximity_factor =
      std::clamp((in.obstacle_ahead_m - config_.stop_distance_m) /
                     (config_.slow_distance_m - config_.stop_distance_m),
                 0.0, 1.0);
  const double v =
      std::min(config_.cruise_speed_mps, robot_.max_speed_mps) * heading_factor * proximity_factor;

  // Feed-forward (Garcia de Marina et al. 2017): the rate at which the field's direction turns as
  // the robot moves with p_dot = v heading, d/dt atan2(m) = (m x J p_dot) / |m|^2, J from the
  // Hessian of phi.
  double feedforward_radps = 0.0;
  if (config_.feedforward) {
    const Vec2 m_dot = guiding_vector_jacobian(phi_, p, direction_sign_, k_e_) * (v * heading);
    feedforward_radps = (m.x() * m_dot.y() - m.y() * m_dot.x()) / (m_norm * m_norm);
  }
  const double w = feedforward_radps + config_.heading_gain_per_s * error_rad;

  output_.command = saturate_skid_steer({v, w}, robot_, config_.track_width_m);
  output_.field_map = m_hat;
  output_.varphi_map = varphi_map_;
  output_.phi_value = path_value(phi_, p);
  output_.heading_error_rad = error_rad;
  return output_;
}

}  // namespace rb5
