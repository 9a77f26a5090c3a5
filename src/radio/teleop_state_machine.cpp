#include "radio/teleop_state_machine.hpp"

#include <algorithm>
#include <cmath>

namespace rb5::radio {

WheelCommand to_wheel_command(const DriveCommand& drive, const RobotConfig& robot) {
  const double forward = std::clamp(drive.forward, -100, 100) / 100.0;
  const double turn = std::clamp(drive.turn, -100, 100) / 100.0;
  return {forward * robot.max_speed_mps, -turn * robot.max_turn_rate_radps};
}

TeleopStateMachine::TeleopStateMachine(TeleopConfig config, TeleopBootState boot)
    : config_(config) {
  out_.estop_latched = boot.estop_latched;
  set_mode(boot.estop_latched ? TeleopMode::emergency_stop : TeleopMode::hold);
}

bool TeleopStateMachine::time_is_sane(double now_s) {
  if (std::isfinite(now_s) && now_s >= latest_s_) {
    latest_s_ = now_s;
    return true;
  }
  // A NaN or a step backwards: every age computed from it would be meaningless (and a negative
  // age keeps a command alive), so end what depends on time: the drive command, manual control.
  // After a step the new timeline counts from now on; a NaN leaves the last good time.
  if (std::isfinite(now_s)) {
    latest_s_ = now_s;
    last_heard_s_ = now_s;
  }
  drive_.reset();
  out_.command = {};
  if (out_.mode == TeleopMode::manual) set_mode(TeleopMode::hold);
  return false;
}

void TeleopStateMachine::set_mode(TeleopMode mode) {
  out_.mode = mode;
  drive_.reset();
  out_.command = {};
  if (mode != TeleopMode::manual) out_.goal.reset();
}

void TeleopStateMachine::goal_finished() {
  if (!out_.goal) return;
  out_.goal.reset();
  drive_.reset();
}

AckStatus TeleopStateMachine::on_message(const Message& message, double now_s) {
  const bool sane_time = time_is_sane(now_s);
  if (sane_time) last_heard_s_ = now_s;
  const bool latched = out_.estop_latched;
  if (const auto* drive = std::get_if<DriveCommand>(&message)) {
    // Joystick input counts only in manual mode; it also cancels a position goal.
    if (out_.mode == TeleopMode::manual && !latched && sane_time) {
      drive_ = *drive;
      last_drive_s_ = now_s;
      any_drive_ = true;
      out_.goal.reset();
    }
    return AckStatus::accepted;
  }
  if (const auto* mode = std::get_if<ModeCommand>(&message)) {
    if (mode->mode == TeleopMode::emergency_stop) {
      out_.estop_latched = true;
      set_mode(TeleopMode::emergency_stop);
      return AckStatus::accepted;
    }
    if (latched) return AckStatus::refused_estop_latched;
    set_mode(mode->mode);
    return AckStatus::accepted;
  }
  if (std::holds_alternative<HandBack>(message)) {
    if (latched) return AckStatus::refused_estop_latched;
    set_mode(TeleopMode::autonomous);
    return AckStatus::accepted;
  }
  if (std::holds_alternative<EstopRelease>(message)) {
    if (latched) {
      out_.estop_latched = false;
      set_mode(TeleopMode::hold);
    }
    return AckStatus::accepted;
  }
  if (const auto* position = std::get_if<PositionCommand>(&message)) {
    if (latched) return AckStatus::refused_estop_latched;
    set_mode(TeleopMode::manual);
    out_.goal = *position;
    return AckStatus::accepted;
  }
  // Acks of our help requests are the link's business; nothing else travels uplink.
  return AckStatus::accepted;
}

const TeleopOutput& TeleopStateMachine::update(double now_s) {
  if (!time_is_sane(now_s)) {
    out_.drive_expired = out_.mode == TeleopMode::manual && !out_.goal;
    out_.autonomy_drives = out_.mode == TeleopMode::autonomous;
    return out_;
  }
  if (out_.mode == TeleopMode::manual && now_s - last_heard_s_ > config_.link_timeout_s)
    set_mode(TeleopMode::hold);  // the person can no longer see or stop what we do
  if (drive_ && now_s - last_drive_s_ > config_.drive_timeout_s) drive_.reset();
  const bool manual = out_.mode == TeleopMode::manual;
  out_.command = manual && drive_ ? to_wheel_command(*drive_, config_.robot) : WheelCommand{};
  out_.drive_expired = manual && !drive_ && !out_.goal;
  out_.autonomy_drives = out_.mode == TeleopMode::autonomous || (manual && out_.goal.has_value());
  return out_;
}

}  // namespace rb5::radio
