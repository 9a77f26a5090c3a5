// The controller's output: a body velocity of base_link. The motor-controller link turns it into
// per-side commands for the left and right wheel sets.
#pragma once

namespace rb5 {

struct WheelCommand {
  double linear_mps = 0.0;     ///< forward speed along base_link x [m/s]
  double angular_radps = 0.0;  ///< yaw rate about base_link z [rad/s], positive = left turn
  bool operator==(const WheelCommand&) const = default;
};

}  // namespace rb5
