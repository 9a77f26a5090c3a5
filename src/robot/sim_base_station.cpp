#include "robot/sim_base_station.hpp"

namespace rb5::robot {

SimBaseStation::SimBaseStation(radio::BaseLink& link, radio::FrameTransport& transport,
                               const SimWorld& world, const sim::OperatorConfig& person)
    : link_(link),
      transport_(transport),
      world_(world),
      person_(world.collision_map(), world.reachable(), person) {}

void SimBaseStation::step(double now_s) {
  if (silent_) {
    // The person's station is off the air: nothing received is answered, nothing is sent.
    while (transport_.receive(std::chrono::milliseconds(0))) {
    }
    return;
  }
  while (auto frame = transport_.receive(std::chrono::milliseconds(0))) {
    auto in = link_.on_frame(frame->bytes, now_s);
    if (in.result.frame) transport_.frame_authenticated();
    if (in.reply) transport_.send(*in.reply);
  }
  // The robot boots holding: once there is a session the person lets it explore, and again
  // whenever it reports anything else while nobody drives and nothing is on its way (a command
  // expires in the link after command_lifetime_s, so it is sent only with a session).
  const auto& telemetry = link_.telemetry();
  const bool robot_autonomous = telemetry && telemetry->mode == radio::TeleopMode::autonomous;
  if (link_.has_session() && !driving_ && !fixed_drive_ && !estop_pressed_ &&
      !link_.commands_pending() &&
      (!autonomy_sent_ || (telemetry && !robot_autonomous && now_s >= next_autonomy_s_))) {
    link_.send_command(radio::ModeCommand{radio::TeleopMode::autonomous});
    autonomy_sent_ = true;
    next_autonomy_s_ = now_s + 5.0;  // telemetry needs time to show the new mode
  }
  for (const radio::HelpRequest& request : link_.take_help_requests()) {
    (void)request;
    ++help_requests_;
    if (!driving_ && !fixed_drive_ && !estop_pressed_) on_help(now_s);
  }
  for (radio::DeliveryReport& report : link_.take_reports()) reports_.push_back(std::move(report));
  if (driving_) drive(now_s);
  if (auto out = link_.next_frame(now_s)) transport_.send(*out);
}

void SimBaseStation::drive_manually(std::optional<radio::DriveCommand> drive) {
  if (drive && !fixed_drive_) link_.send_command(radio::ModeCommand{radio::TeleopMode::manual});
  if (!drive && fixed_drive_) link_.send_command(radio::HandBack{});
  fixed_drive_ = drive;
  link_.set_joystick(drive);
}

void SimBaseStation::press_estop(double now_s) {
  estop_pressed_ = true;
  if (driving_) {
    driving_ = false;  // the person's intervention ends with the e-stop
    SimIntervention& iv = interventions_.back();
    iv.end_s = now_s;
    iv.driven_m = person_.driven_m();
    iv.gave_up = true;
  }
  fixed_drive_.reset();
  link_.set_joystick(std::nullopt);
  link_.send_command(radio::ModeCommand{radio::TeleopMode::emergency_stop});
}

void SimBaseStation::release_estop() {
  if (!estop_pressed_) return;
  estop_pressed_ = false;
  link_.send_command(radio::EstopRelease{});
}

void SimBaseStation::on_help(double now_s) {
  if (!person_.begin(world_.true_pose(), world_.seen(), now_s)) {
    nothing_left_ = true;
    return;
  }
  driving_ = true;
  SimIntervention iv;
  iv.request_s = now_s;
  iv.start_s = now_s;
  interventions_.push_back(iv);
  link_.send_command(radio::ModeCommand{radio::TeleopMode::manual});
}

void SimBaseStation::drive(double now_s) {
  const sim::JoystickCommand js = person_.step(world_.true_pose(), now_s);
  if (person_.done()) {
    link_.set_joystick(std::nullopt);
    link_.send_command(radio::HandBack{});
    driving_ = false;
    SimIntervention& iv = interventions_.back();
    iv.end_s = now_s;
    iv.driven_m = person_.driven_m();
    iv.gave_up = person_.gave_up();
    return;
  }
  // The radio's turn is positive to the right, the simulator's joystick to the left.
  link_.set_joystick(radio::DriveCommand{-js.turn, js.forward});
}

}  // namespace rb5::robot
