// Body velocity -> left/right duty (skid steering), and side duty -> six DRV8871 input pairs.
#pragma once

#include <array>
#include <cstdint>

#include "protocol.hpp"

namespace rb5::motor {

constexpr int kDriverCount = 6;
/// Drivers 0..2 are the left set (front, middle, rear), 3..5 the right set.
constexpr int kDriversPerSide = 3;

struct SideDuty {
  float left = 0.0f;  ///< -1..1
  float right = 0.0f;
};

/// One DRV8871: IN1/IN2 levels, 0..pwm_full, pwm_full = always high, 0 = always low. Slow decay
/// (drive/brake, TI SLVSCY9 7.3.1): forward holds IN1 high and PWMs IN2 with the brake time, so
/// the off-time brakes instead of leaving the bridge Hi-Z and speed follows duty under load.
///   forward d > 0: IN1 = full, IN2 = (1 - d) x full;   reverse: IN1 = (1 - |d|) x full, IN2 = full
///   zero: brake (both high), or coast (both low) when asked (idle: the DRV8871 sleeps after
///   about 1 ms of both-low).
struct PwmPair {
  std::uint16_t in1 = 0;
  std::uint16_t in2 = 0;
  bool operator==(const PwmPair& o) const { return in1 == o.in1 && in2 == o.in2; }
};

using DriverPwm = std::array<PwmPair, kDriverCount>;

/// v and omega are clamped to the configured limits; if a side would exceed full duty both
/// sides are scaled by the same factor, so the curvature of the path is kept.
SideDuty mix_velocity(const DriveVelocity& command, const Config& config);

/// Converts a wire duty (1/10000) to -1..1.
inline float duty_from_wire(std::int16_t v) {
  return static_cast<float>(v) / static_cast<float>(kDutyScale);
}
/// Converts -1..1 to the wire (rounded, clamped).
std::int16_t duty_to_wire(float duty);

/// What a driver does at zero duty.
enum class ZeroDuty : std::uint8_t { kBrake, kCoast };

/// The six driver input pairs for the side duties; `pwm_full` is the always-high level (4096 at
/// 12-bit resolution in the Teensy core).
DriverPwm to_driver_pwm(const SideDuty& duty, std::uint8_t invert_mask, std::uint16_t pwm_full,
                        ZeroDuty at_zero);

}  // namespace rb5::motor
