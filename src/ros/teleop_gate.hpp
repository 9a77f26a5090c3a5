// ROS-side take-over / hand-back / hold / e-stop (services of the rb5 node) in front of the
// motor output: a teleop node can drive (its Twist on a topic, expiring after
// `command_lifetime_s`), hold the robot still, or latch an e-stop that only an explicit release
// clears. The LoRa link keeps its own authority inside the runtime; this gate only narrows what
// reaches the motors (an e-stop from either side stops them).
#pragma once
#include <string>

#include "robot/motor_output.hpp"

namespace rb5::ros1 {

enum class GateMode { kAutonomous, kManual, kHold, kEstop };
const char* to_string(GateMode mode);

class TeleopGate : public robot::MotorOutput {
 public:
  /// `command_lifetime_s`: a manual command older than this is replaced by zero [s; 0.05 .. 5].
  TeleopGate(robot::MotorOutput& inner, double command_lifetime_s);

  /// Mode changes; an e-stop is latched: set_mode() cannot leave it, release_estop() goes to hold.
  /// Returns false (and changes nothing) when e-stopped.
  bool set_mode(GateMode mode);
  void release_estop();
  GateMode mode() const { return mode_; }
  /// The teleop's command at `now_s` (manual mode drives with it while fresh).
  void set_manual_command(const WheelCommand& command, double now_s);
  /// The gate's clock for the command lifetime (the node's ROS time).
  void set_time(double now_s) { now_s_ = now_s; }

  void command(const WheelCommand& command) override;
  void stop() override { inner_.stop(); }
  void service(std::chrono::milliseconds max_wait) override { inner_.service(max_wait); }
  bool link_up() const override { return inner_.link_up(); }
  double battery_v() const override { return inner_.battery_v(); }

 private:
  robot::MotorOutput& inner_;
  double lifetime_s_;
  GateMode mode_ = GateMode::kAutonomous;
  WheelCommand manual_;
  double manual_stamp_s_ = -1e300;
  double now_s_ = 0.0;
};

}  // namespace rb5::ros1
