// The explorer's body velocity (SI, double) as the motor protocol's fixed-point fields.
#pragma once

#include <optional>

#include "common/wheel_command.hpp"
#include "core/protocol.hpp"

namespace rb5 {

/// m/s -> mm/s and rad/s -> mrad/s, rounded and saturated to int16. A non-finite field gives
/// nullopt: the caller stops instead of sending garbage.
std::optional<motor::DriveVelocity> to_drive_velocity(const WheelCommand& command);

/// -1..1 per side -> 1/10000, clamped; nullopt if not finite.
std::optional<motor::DriveSides> to_drive_sides(double left, double right);

}  // namespace rb5
