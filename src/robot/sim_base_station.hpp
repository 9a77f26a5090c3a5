// The base station of `rb5 robot --sim`: the simulator's scripted person (sim::ScriptedOperator)
// behind a real BaseLink on a real radio transport (the base-side RN2903 emulator). It hands the
// robot to autonomy once the link is up; when a help request arrives over the radio it takes
// over (manual mode), drives with joystick frames over LoRa, then hands back. The person sees the
// robot and the map as the simulator's operator does (true pose, what was seen); every command
// reaches the robot only through the radio.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "radio/base_link.hpp"
#include "radio/frame_transport.hpp"
#include "robot/sim_world.hpp"
#include "sim/scripted_operator.hpp"

namespace rb5::robot {

struct SimIntervention {
  double request_s = 0.0;  ///< the help request reached the base station
  double start_s = 0.0;    ///< manual mode acknowledged
  double end_s = -1.0;     ///< hand-back sent (-1: still driving)
  double driven_m = 0.0;
  bool gave_up = false;
};

class SimBaseStation {
 public:
  /// References must outlive this.
  SimBaseStation(radio::BaseLink& link, radio::FrameTransport& transport, const SimWorld& world,
                 const sim::OperatorConfig& person);

  /// One base-station cycle at `now_s`: frames in, the person, frames out.
  void step(double now_s);
  /// The person could find nothing left to explore when asked for help.
  bool nothing_left() const { return nothing_left_; }
  bool driving() const { return driving_; }
  const std::vector<SimIntervention>& interventions() const { return interventions_; }
  int help_requests() const { return help_requests_; }
  const radio::BaseLink& link() const { return link_; }
  /// The person takes over now and holds the joystick at `drive` (nullopt: hands back), instead
  /// of the scripted drive (a test's person).
  void drive_manually(std::optional<radio::DriveCommand> drive);
  /// The person stops answering (a fault: the robot's link goes quiet while it is driven).
  void set_silent(bool silent) { silent_ = silent; }
  /// The person presses the e-stop (sent reliably, with retries): nobody drives and no
  /// autonomy is asked for until release_estop().
  void press_estop(double now_s);
  /// The person releases the e-stop; the robot holds until the person lets it explore again
  /// (as after boot).
  void release_estop();
  bool estop_pressed() const { return estop_pressed_; }
  /// Every command's delivery report (acknowledged, or given up after the link's retries), in
  /// the order they completed.
  const std::vector<radio::DeliveryReport>& reports() const { return reports_; }

 private:
  void on_help(double now_s);
  void drive(double now_s);

  radio::BaseLink& link_;
  radio::FrameTransport& transport_;
  const SimWorld& world_;
  sim::ScriptedOperator person_;
  bool autonomy_sent_ = false;
  double next_autonomy_s_ = 0.0;
  bool driving_ = false;
  bool nothing_left_ = false;
  bool silent_ = false;
  bool estop_pressed_ = false;
  std::vector<radio::DeliveryReport> reports_;
  std::optional<radio::DriveCommand> fixed_drive_;
  int help_requests_ = 0;
  std::vector<SimIntervention> interventions_;
};

}  // namespace rb5::robot
