#include "ros/teleop_gate.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ros/param_range.hpp"

namespace rb5::ros1 {

const char* to_string(GateMode mode) {
  switch (mode) {
    case GateMode::kAutonomous:
      return "autonomous";
    case GateMode::kManual:
      return "manual";
    case GateMode::kHold:
      return "hold";
    case GateMode::kEstop:
      return "estop";
  }
  return "?";
}

TeleopGate::TeleopGate(robot::MotorOutput& inner, double command_lifetime_s)
    : inner_(inner), lifetime_s_(command_lifetime_s) {
  check_param_range("rb5 ROS node", "teleop_command_lifetime_s", command_lifetime_s, 0.05, 5.0);
}

bool TeleopGate::set_mode(GateMode mode) {
  if (mode_ == GateMode::kEstop && mode != GateMode::kEstop) return false;
  mode_ = mode;
  if (mode_ == GateMode::kEstop) inner_.stop();
  return true;
}

void TeleopGate::release_estop() {
  if (mode_ == GateMode::kEstop) mode_ = GateMode::kHold;
}

void TeleopGate::set_manual_command(const WheelCommand& command, double now_s) {
  if (!std::isfinite(command.linear_mps) || !std::isfinite(command.angular_radps)) return;
  manual_ = command;
  manual_stamp_s_ = now_s;
}

void TeleopGate::command(const WheelCommand& command) {
  switch (mode_) {
    case GateMode::kAutonomous:
      inner_.command(command);
      return;
    case GateMode::kManual:
      inner_.command(now_s_ - manual_stamp_s_ <= lifetime_s_ ? manual_ : WheelCommand{});
      return;
    case GateMode::kHold:
      inner_.command(WheelCommand{});
      return;
    case GateMode::kEstop:
      inner_.stop();
      return;
  }
}

}  // namespace rb5::ros1
