#include "drive/wheel_command_conversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rb5 {

namespace {

std::int16_t saturate_round(double value, double limit) {
  return static_cast<std::int16_t>(std::lround(std::clamp(value, -limit, limit)));
}

}  // namespace

std::optional<motor::DriveVelocity> to_drive_velocity(const WheelCommand& command) {
  if (!std::isfinite(command.linear_mps) || !std::isfinite(command.angular_radps)) {
    return std::nullopt;
  }
  constexpr double kInt16 = std::numeric_limits<std::int16_t>::max();
  return motor::DriveVelocity{saturate_round(command.linear_mps * 1000.0, kInt16),
                              saturate_round(command.angular_radps * 1000.0, kInt16)};
}

std::optional<motor::DriveSides> to_drive_sides(double left, double right) {
  if (!std::isfinite(left) || !std::isfinite(right)) return std::nullopt;
  constexpr double kScale = motor::kDutyScale;
  return motor::DriveSides{saturate_round(left * kScale, kScale),
                           saturate_round(right * kScale, kScale)};
}

}  // namespace rb5
