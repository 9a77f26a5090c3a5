// The robot's side of teleoperation as a plain-data state machine (no I/O): feed it the
// authenticated uplink messages and call update(now) once per tick; it says which mode is in
// force and which wheel command the teleoperator gives.
//
// Rules (SPEC "Human intervention", issue 5):
//  - a manual drive command expires: the robot stops drive_timeout_s (1 s) after the last one;
//  - an emergency stop latches until an explicit EstopRelease (then hold, never straight back to
//    motion); while latched every other mode change is refused;
//  - autonomy resumes only on hand-back (HandBack, or Mode autonomous);
//  - the link going quiet (no authentic uplink frame for link_timeout_s) in manual mode, or while
//    going to a position, means hold;
//  - boot: hold, or the e-stop if it was latched when the robot went down (TeleopBootState, read
//    from the latch file by the adapter): autonomy only once the base station says so;
//  - time that is not finite or runs backwards ends a drive command and a manual session (a
//    stepped clock must never keep a command alive).
// Mapping of the joystick to base_link velocities (RobotConfig limits):
//   linear_mps    =  forward / 100 * max_speed_mps
//   angular_radps = -turn    / 100 * max_turn_rate_radps   (turn > 0 = right = clockwise)
#pragma once

#include <limits>
#include <optional>

#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "radio/messages.hpp"

namespace rb5::radio {

struct TeleopConfig {
  double drive_timeout_s = 1.0;
  double link_timeout_s = 3.0;
  RobotConfig robot;
};

/// What the robot remembers across a restart (plain data; estop_latch_file.hpp keeps it on disk).
struct TeleopBootState {
  bool estop_latched = false;
};

struct TeleopOutput {
  TeleopMode mode = TeleopMode::hold;
  bool estop_latched = false;
  /// The teleoperator's command; zero in hold and e-stop, and when the drive command expired.
  WheelCommand command;
  /// True when the explorer drives (autonomous mode, or going to `goal`): its command applies.
  bool autonomy_drives = false;
  /// A position command in force (map frame); the explorer plans to it.
  std::optional<PositionCommand> goal;
  bool drive_expired = false;  ///< in manual mode with no fresh drive command
};

/// The joystick mapping above.
WheelCommand to_wheel_command(const DriveCommand& drive, const RobotConfig& robot);

class TeleopStateMachine {
 public:
  explicit TeleopStateMachine(TeleopConfig config = {}, TeleopBootState boot = {});

  /// An authenticated uplink message received at now_s. Returns the ack status for messages
  /// that are acknowledged (ignored for drive commands).
  AckStatus on_message(const Message& message, double now_s);
  /// The goal was reached (or abandoned) by the explorer: back to manual, stopped.
  void goal_finished();
  /// Once per tick: applies the timeouts.
  const TeleopOutput& update(double now_s);
  const TeleopOutput& output() const { return out_; }
  /// When the last drive command (in force or expired) was heard; nullopt: none yet.
  std::optional<double> last_drive_s() const {
    return any_drive_ ? std::optional<double>(last_drive_s_) : std::nullopt;
  }

 private:
  void set_mode(TeleopMode mode);
  /// False (and the drive command dropped, manual mode ended) when now_s is not finite or before
  /// the latest time seen.
  bool time_is_sane(double now_s);
  TeleopConfig config_;
  TeleopOutput out_;
  std::optional<DriveCommand> drive_;
  double last_drive_s_ = 0.0;
  bool any_drive_ = false;  ///< a drive command was heard (last_drive_s_ is its time)
  double last_heard_s_ = 0.0;
  double latest_s_ = -std::numeric_limits<double>::infinity();  ///< latest time seen
};

}  // namespace rb5::radio
