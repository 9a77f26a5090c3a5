#include "motor_mixer.hpp"

#include <algorithm>
#include <cmath>

namespace rb5::motor {

SideDuty mix_velocity(const DriveVelocity& command, const Config& config) {
  const float max_v = static_cast<float>(config.max_speed_mmps);
  const float max_w = static_cast<float>(config.max_turn_rate_mradps);
  const float v_mmps = std::clamp(static_cast<float>(command.linear_mmps), -max_v, max_v);
  const float w_mradps = std::clamp(static_cast<float>(command.angular_mradps), -max_w, max_w);
  // mm/s from mrad/s times mm: the 1e-3 cancels the milli of mrad.
  const float turn_mmps = w_mradps * 1e-3f * 0.5f * static_cast<float>(config.track_width_mm);
  const float full = static_cast<float>(config.full_duty_speed_mmps);
  float left = (v_mmps - turn_mmps) / full;
  float right = (v_mmps + turn_mmps) / full;
  const float peak = std::max(std::fabs(left), std::fabs(right));
  if (peak > 1.0f) {
    left /= peak;
    right /= peak;
  }
  return {left, right};
}

std::int16_t duty_to_wire(float duty) {
  const float scaled = std::clamp(duty, -1.0f, 1.0f) * static_cast<float>(kDutyScale);
  return static_cast<std::int16_t>(std::lround(scaled));
}

DriverPwm to_driver_pwm(const SideDuty& duty, std::uint8_t invert_mask, std::uint16_t pwm_full,
                        ZeroDuty at_zero) {
  DriverPwm out{};
  for (int i = 0; i < kDriverCount; ++i) {
    float d = i < kDriversPerSide ? duty.left : duty.right;
    if (invert_mask & (1u << i)) d = -d;
    d = std::clamp(d, -1.0f, 1.0f);
    auto& pair = out[static_cast<std::size_t>(i)];
    if (d == 0.0f && at_zero == ZeroDuty::kCoast) continue;  // both low
    // The share of each period spent braking (both inputs high).
    const auto brake = static_cast<std::uint16_t>(std::lround((1.0f - std::fabs(d)) * pwm_full));
    pair.in1 = d < 0.0f ? brake : pwm_full;
    pair.in2 = d < 0.0f ? pwm_full : brake;
  }
  return out;
}

}  // namespace rb5::motor
