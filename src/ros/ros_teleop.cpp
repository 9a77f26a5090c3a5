#include "ros/ros_teleop.hpp"

#include <algorithm>
#include <cmath>

namespace rb5::ros1 {

const char* to_string(TeleopRequest request) {
  switch (request) {
    case TeleopRequest::kTakeOver:
      return "take_over";
    case TeleopRequest::kHandBack:
      return "hand_back";
    case TeleopRequest::kHold:
      return "hold";
    case TeleopRequest::kEstop:
      return "estop";
    case TeleopRequest::kReleaseEstop:
      return "release_estop";
  }
  return "?";
}

std::optional<TeleopRequest> teleop_request_from(std::string_view name) {
  for (auto r : {TeleopRequest::kTakeOver, TeleopRequest::kHandBack, TeleopRequest::kHold,
                 TeleopRequest::kEstop, TeleopRequest::kReleaseEstop}) {
    if (name == to_string(r)) return r;
  }
  return std::nullopt;
}

radio::Message teleop_message(TeleopRequest request) {
  switch (request) {
    case TeleopRequest::kTakeOver:
      return radio::ModeCommand{radio::TeleopMode::manual};
    case TeleopRequest::kHandBack:
      return radio::HandBack{};
    case TeleopRequest::kHold:
      return radio::ModeCommand{radio::TeleopMode::hold};
    case TeleopRequest::kEstop:
      return radio::ModeCommand{radio::TeleopMode::emergency_stop};
    case TeleopRequest::kReleaseEstop:
      return radio::EstopRelease{};
  }
  return radio::ModeCommand{radio::TeleopMode::hold};
}

std::optional<radio::DriveCommand> drive_from_twist(double linear_mps, double angular_radps,
                                                    const RobotConfig& robot) {
  if (!std::isfinite(linear_mps) || !std::isfinite(angular_radps)) return std::nullopt;
  const auto percent = [](double value, double top) {
    return static_cast<int>(std::lround(std::clamp(value / top, -1.0, 1.0) * 100.0));
  };
  return radio::DriveCommand{-percent(angular_radps, robot.max_turn_rate_radps),
                             percent(linear_mps, robot.max_speed_mps)};
}

radio::TeleopConfig ros_teleop_config(double command_lifetime_s, double quiet_timeout_s,
                                      const RobotConfig& robot) {
  radio::TeleopConfig c;
  c.drive_timeout_s = command_lifetime_s;
  c.link_timeout_s = quiet_timeout_s;
  c.robot = robot;
  return c;
}

}  // namespace rb5::ros1
