// A crude model of the robot's two wheel sets for the emulator: first-order wheel speed response
// to duty, encoder counts from distance, battery sag with load. Enough to make encoders move and
// stall detection meaningful, not a dynamics simulator.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/motor_mixer.hpp"

namespace rb5::motor {

struct PlantConfig {
  double full_duty_speed_mps = 0.6;  ///< wheel ground speed at duty 1.0 (matches Config)
  double time_constant_s = 0.15;     ///< motor + gearbox + robot inertia
  double counts_per_m = 6875.0;      ///< 12 CPR x4 edges x 90:1 gear / (pi x 0.2 m wheel)
  double battery_v = 25.6;           ///< 8S LiFePO4 nominal
  double battery_sag_v_per_duty = 0.4;
  bool stall_left = false;  ///< wheels blocked: duty produces no motion
  bool stall_right = false;
};

class MotorPlant {
 public:
  explicit MotorPlant(const PlantConfig& config) : config_(config) {}

  void update(const SideDuty& duty, double dt_s) {
    const double alpha = 1.0 - std::exp(-dt_s / config_.time_constant_s);
    speed_left_mps_ += (target(duty.left, config_.stall_left) - speed_left_mps_) * alpha;
    speed_right_mps_ += (target(duty.right, config_.stall_right) - speed_right_mps_) * alpha;
    distance_left_m_ += speed_left_mps_ * dt_s;
    distance_right_m_ += speed_right_mps_ * dt_s;
    load_ = std::fabs(static_cast<double>(duty.left)) + std::fabs(static_cast<double>(duty.right));
  }

  /// Raw counts as the encoder pins give them. The right set is mounted mirrored and wired like
  /// the left (rb5_motor/pins.h), so its encoder counts down when the robot drives forward; the
  /// board's boot default encoder_invert_mask (right) turns that back into forward = positive.
  std::int32_t encoder_left() const { return counts(distance_left_m_); }
  std::int32_t encoder_right() const { return -counts(distance_right_m_); }
  double speed_left_mps() const { return speed_left_mps_; }
  double speed_right_mps() const { return speed_right_mps_; }
  std::uint16_t battery_mv() const {
    return static_cast<std::uint16_t>(
        std::lround(1000.0 * (config_.battery_v - config_.battery_sag_v_per_duty * load_)));
  }

 private:
  double target(float duty, bool stalled) const {
    return stalled ? 0.0 : static_cast<double>(duty) * config_.full_duty_speed_mps;
  }
  std::int32_t counts(double distance_m) const {
    return static_cast<std::int32_t>(std::floor(distance_m * config_.counts_per_m));
  }

  PlantConfig config_;
  double speed_left_mps_ = 0.0;
  double speed_right_mps_ = 0.0;
  double distance_left_m_ = 0.0;
  double distance_right_m_ = 0.0;
  double load_ = 0.0;
};

}  // namespace rb5::motor
