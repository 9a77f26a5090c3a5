#include "robot/robot_runtime.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "path/path_sampling.hpp"
#include "robot/allocator_settings.hpp"

namespace rb5::robot {
namespace {

using namespace std::chrono_literals;

/// How much of an unbounded line path the base station's preview shows [m].
constexpr double kPathPreviewLengthM = 4.0;

void check_range(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi)) {
    throw std::invalid_argument(std::string("robot runtime: ") + name + " = " +
                                std::to_string(value) + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
  }
}

bool finite(const WheelCommand& c) {
  return std::isfinite(c.linear_mps) && std::isfinite(c.angular_radps);
}

nlohmann::json pose_json(const Pose2& p) {
  return {{"x_m", p.x_m}, {"y_m", p.y_m}, {"yaw_rad", p.yaw_rad}};
}

radio::RobotActivity activity_of(ExplorerState state) {
  switch (state) {
    case ExplorerState::kExploring:
    case ExplorerState::kTravelling:
      return radio::RobotActivity::exploring;
    case ExplorerState::kRecovering:
      return radio::RobotActivity::recovering;
    case ExplorerState::kStuck:
      return radio::RobotActivity::stuck;
    case ExplorerState::kManual:
      return radio::RobotActivity::teleoperated;
    case ExplorerState::kDone:
      return radio::RobotActivity::finished;
  }
  return radio::RobotActivity::idle;
}

Driver driver_of(const radio::TeleopOutput& out) {
  if (out.estop_latched || out.mode == radio::TeleopMode::emergency_stop) return Driver::kEstop;
  switch (out.mode) {
    case radio::TeleopMode::autonomous:
      return out.goal ? Driver::kHold : Driver::kAutonomy;
    case radio::TeleopMode::manual:
      return Driver::kManual;
    default:
      return Driver::kHold;
  }
}

}  // namespace

const char* to_string(Driver driver) {
  switch (driver) {
    case Driver::kAutonomy:
      return "autonomy";
    case Driver::kManual:
      return "manual";
    case Driver::kHold:
      return "hold";
    case Driver::kEstop:
      return "estop";
  }
  return "?";
}

void validate(const RuntimeOptions& options) {
  check_range(options.control_period_s, 0.005, 0.5, "control_period_s");
  check_range(options.planning_period_s, 0.01, 60.0, "planning_period_s");
  check_range(options.max_radio_frames_per_step, 1, 1000, "max_radio_frames_per_step");
  check_range(options.planning_hold_s, 0.0, 1.0, "planning_hold_s");
  check_mmap_threshold(options.mmap_threshold_bytes, "mmap_threshold_bytes");
  if (options.standing_help_after_s != 0.0)
    check_range(options.standing_help_after_s, 1.0, 600.0, "standing_help_after_s");
}

RobotRuntime::RobotRuntime(const Config& config, SensorSource& sensor, PoseSource& pose,
                           MotorOutput& motors, EventLog& log, RuntimeOptions options,
                           std::optional<TeleopPorts> teleop)
    : explorer_(config),
      sensor_(sensor),
      pose_source_(pose),
      motors_(motors),
      log_(log),
      options_(options),
      teleop_(teleop),
      planning_period_s_(config.explorer.planning_period_s),
      frame_age_margin_s_(config.explorer.frame_age_margin_s) {
  validate(options_);
  set_mmap_threshold(options_.mmap_threshold_bytes);
  if (options_.map_report && teleop_) map_reporter_.emplace(*options_.map_report);
  driver_ = decide_driver();
  if (options_.planning_thread) planner_ = std::thread([this] { planning_loop(); });
}

RobotRuntime::~RobotRuntime() {
  {
    std::lock_guard lock(job_mutex_);
    planner_stop_ = true;
  }
  job_cv_.notify_all();
  if (planner_.joinable()) planner_.join();
}

bool RobotRuntime::planning_idle() const {
  std::lock_guard lock(job_mutex_);
  return !job_running_;
}

void RobotRuntime::wait_planning_idle() const {
  std::unique_lock lock(job_mutex_);
  job_cv_.wait(lock, [&] { return !job_running_; });
}

void RobotRuntime::planning_loop() {
  std::unique_lock lock(job_mutex_);
  for (;;) {
    job_cv_.wait(lock, [&] { return planner_stop_ || job_frame_.has_value(); });
    if (planner_stop_) return;
    SensorFrame frame = std::move(*job_frame_);
    job_frame_.reset();
    const Pose2 pose_map = job_pose_map_;
    lock.unlock();
    run_update(frame, pose_map);
    lock.lock();
    job_running_ = false;
    job_done_ = true;
    job_cv_.notify_all();
  }
}

void RobotRuntime::run_update(const SensorFrame& frame, const Pose2& pose_map) {
  std::string error;
  {
    std::lock_guard explorer_lock(explorer_mutex_);
    if (before_update_) before_update_();  // inside: it stands for a slow update()
    try {
      // The frame is planned at its capture time: control() then sees its true age.
      if (frame.is_cloud) {
        explorer_.update(frame.cloud_view(), pose_map, frame.stamp_s);
      } else {
        explorer_.update(frame.depth_view(), pose_map, frame.stamp_s);
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  std::lock_guard lock(job_mutex_);
  job_error_ = error;
}

Driver RobotRuntime::decide_driver() {
  if (!teleop_ && !local_teleop_) return Driver::kAutonomy;
  // The more cautious of the two sources: e-stop, then manual (a person drives), hold, autonomy.
  const auto rank = [](Driver d) {
    return d == Driver::kEstop ? 3 : d == Driver::kManual ? 2 : d == Driver::kHold ? 1 : 0;
  };
  Driver driver = Driver::kAutonomy;
  if (teleop_) driver = driver_of(teleop_->link.output());
  if (local_teleop_) {
    const Driver local = driver_of(local_teleop_->output());
    if (!teleop_ || rank(local) > rank(driver)) driver = local;
  }
  return driver;
}

void RobotRuntime::set_local_teleop(radio::TeleopStateMachine* teleop) {
  local_teleop_ = teleop;
  driver_ = decide_driver();
}

WheelCommand RobotRuntime::manual_command() const {
  if (teleop_ && teleop_->link.output().mode == radio::TeleopMode::manual)
    return teleop_->link.output().command;
  return local_teleop_ ? local_teleop_->output().command : WheelCommand{};
}

void RobotRuntime::step(double now_s) {
  if (shut_down_) return;
  if (!std::isfinite(now_s) || now_s < latest_now_s_) {
    log_.write(latest_now_s_, "fault", {{"what", "clock"}, {"now_s", now_s}});
    return;
  }
  latest_now_s_ = now_s;
  if (!started_) {
    started_ = true;
    next_control_s_ = now_s;
    last_frame_received_s_ = now_s;
    log_.write(now_s, "start", {{"driver", to_string(driver_)}});
  }
  poll_pose(now_s);
  if (teleop_) service_radio(now_s);
  plan(now_s);
  if (now_s >= next_control_s_) {
    control_tick(now_s);
    // Ticks keep their phase; a loop that fell behind skips the missed ones.
    next_control_s_ += options_.control_period_s;
    if (next_control_s_ <= now_s) next_control_s_ = now_s + options_.control_period_s;
  }
  motors_.service(0ms);
}

void RobotRuntime::poll_pose(double now_s) {
  auto sample = pose_source_.poll(now_s);
  if (!sample) return;
  if (sample->loop_closure) {
    ++counters_.loop_closures;
    if (planning_idle()) {
      explorer_.notify_pose_jump();
    } else {
      pending_pose_jump_ = true;  // told at the next control tick that has the explorer
    }
    log_.write(now_s, "loop_closure", {{"pose_map", pose_json(sample->pose_map)}});
  }
  if (!sample->pose_map.is_finite() || !std::isfinite(sample->stamp_s)) {
    // Kept: control() answers a non-finite pose with zero; planning skips it.
    log_.write(now_s, "fault", {{"what", "pose_not_finite"}, {"stamp_s", sample->stamp_s}});
  }
  pose_ = sample;
}

void RobotRuntime::service_radio(double now_s) {
  auto& link = teleop_->link;
  auto& transport = teleop_->transport;
  for (int i = 0; i < options_.max_radio_frames_per_step; ++i) {
    auto frame = transport.receive(0ms);
    if (!frame) break;
    ++counters_.radio_frames_in;
    auto in = link.on_frame(frame->bytes, now_s, frame->rssi_dbm, frame->snr_db);
    if (!in.result.frame) {
      ++counters_.radio_frames_rejected;
      log_.write(now_s, "radio_rejected", {{"error", in.result.error}});
      continue;
    }
    transport.frame_authenticated();
    if (in.reply && transport.send(*in.reply)) ++counters_.radio_frames_out;
  }
  link.update(now_s);
  for (const auto& report : link.take_help_reports()) {
    log_.write(now_s, "help_delivery", {{"delivered", report.delivered}});
  }
  auto out = link.next_frame(now_s, telemetry());
  if (!out && link.has_session()) {
    if (auto map = map_message(now_s)) {
      out = link.map_frame(now_s, *map);
      if (!out) map_reporter_->not_sent(now_s);  // the air is taken: the same message again later
    }
  }
  if (out) {
    if (transport.send(*out)) {
      ++counters_.radio_frames_out;
    } else {
      ++counters_.radio_send_failures;
    }
  }
  // A lost link shows in the log whoever drives (in autonomy nothing else would show it).
  if (link.quiet() != radio_quiet_) {
    radio_quiet_ = link.quiet();
    log_.write(now_s, radio_quiet_ ? "fault" : "recovered",
               {{"what", "radio_link"}, {"telemetry_unanswered", link.unanswered_telemetry()}});
  }
}

std::optional<radio::Message> RobotRuntime::map_message(double now_s) {
  if (!map_reporter_ || !planning_idle()) return std::nullopt;  // the explorer is busy
  std::vector<Vec2> path_map;
  switch (explorer_.state()) {
    case ExplorerState::kTravelling:
      path_map = explorer_.travel_path();
      break;
    case ExplorerState::kExploring:
    case ExplorerState::kRecovering:
      path_map =
          sample_path(explorer_.output().phi, kPathPreviewLengthM, radio::kPathPreviewPoints);
      break;
    default:
      break;  // standing: no path
  }
  return map_reporter_->next(explorer_.explored(), path_map, now_s);
}

radio::Telemetry RobotRuntime::telemetry() const {
  radio::Telemetry t;
  if (pose_ && pose_->pose_map.is_finite()) {
    t.x_m = pose_->pose_map.x_m;
    t.y_m = pose_->pose_map.y_m;
    t.yaw_rad = pose_->pose_map.yaw_rad;
  }
  t.activity = activity_of(status_.state);
  const double coverage = status_.coverage;
  t.coverage_percent = std::isfinite(coverage) ? std::clamp(coverage * 100.0, 0.0, 100.0) : 0.0;
  const double battery_v = motors_.battery_v();
  if (std::isfinite(battery_v)) t.battery_v = std::clamp(battery_v, 0.0, 51.0);
  return t;
}

void RobotRuntime::plan(double now_s) {
  finish_plan(now_s);
  if (auto frame = sensor_.poll(now_s)) {
    ++counters_.frames_received;
    last_frame_received_s_ = now_s;
    if (pending_frame_) ++counters_.frames_skipped;
    pending_frame_ = std::move(frame);
  }
  if (!pending_frame_ || now_s - last_plan_s_ < options_.planning_period_s) return;
  if (!planning_idle()) return;  // the planning thread is busy: the newest frame waits
  SensorFrame frame = std::move(*pending_frame_);
  pending_frame_.reset();
  if (!(frame.stamp_s > last_frame_stamp_s_) || !std::isfinite(frame.stamp_s)) {
    ++counters_.frames_skipped;
    log_.write(now_s, "fault",
               {{"what", "frame_stamp_not_increasing"}, {"stamp_s", frame.stamp_s}});
    return;
  }
  if (!pose_ || !pose_->pose_map.is_finite()) {
    ++counters_.frames_without_pose;
    return;
  }
  last_frame_stamp_s_ = frame.stamp_s;
  last_plan_s_ = now_s;
  {
    std::lock_guard lock(job_mutex_);
    job_running_ = true;
    job_started_s_ = now_s;
    job_stamp_s_ = frame.stamp_s;
    job_pose_map_ = pose_->pose_map;
    if (options_.planning_thread) {
      job_frame_ = std::move(frame);
      job_cv_.notify_all();
    }
  }
  if (options_.planning_thread) {
    if (lockstep_planning_) {
      wait_planning_idle();
      finish_plan(now_s);
    }
    return;
  }
  run_update(frame, pose_->pose_map);
  {
    std::lock_guard lock(job_mutex_);
    job_running_ = false;
    job_done_ = true;
  }
  finish_plan(now_s);
}

void RobotRuntime::finish_plan(double now_s) {
  std::string error;
  double started_s = 0.0;
  double stamp_s = 0.0;
  {
    std::lock_guard lock(job_mutex_);
    if (!job_done_) return;
    job_done_ = false;
    error = job_error_;
    started_s = job_started_s_;
    stamp_s = job_stamp_s_;
  }
  // The explorer is idle now (only this thread starts a job): read without its lock.
  counters_.longest_planning_s = std::max(counters_.longest_planning_s, now_s - started_s);
  if (!error.empty()) {
    ++counters_.explorer_errors;
    motors_.stop();
    log_.write(now_s, "fault", {{"what", "explorer_update"}, {"error", error}});
    return;
  }
  ++counters_.planning_steps;
  if (explorer_.output().blind) log_.write(now_s, "blind_frame", {{"stamp_s", stamp_s}});
  note_explorer_state(now_s);
}

void RobotRuntime::note_explorer_state(double now_s) {
  status_.state = explorer_.state();
  status_.explored_area_m2 = explorer_.output().explored_area_m2;
  status_.coverage = explorer_.output().coverage;
  const ExplorerState state = explorer_.state();
  if (state == explorer_state_) return;
  log_.write(now_s, "explorer_state",
             {{"from", to_string(explorer_state_)},
              {"to", to_string(state)},
              {"stuck_reason", to_string(explorer_.stuck_reason())}});
  explorer_state_ = state;
  if (state == ExplorerState::kStuck && pose_) {
    ++counters_.help_requests;
    radio::HelpRequest request;
    request.reason = radio::HelpReason::stuck;
    request.x_m = pose_->pose_map.is_finite() ? pose_->pose_map.x_m : 0.0;
    request.y_m = pose_->pose_map.is_finite() ? pose_->pose_map.y_m : 0.0;
    if (teleop_) teleop_->link.request_help(request);
    log_.write(now_s, "help_request",
               {{"reason", to_string(explorer_.stuck_reason())}, {"sent", teleop_.has_value()}});
  }
}

WheelCommand RobotRuntime::explorer_command(double now_s) {
  std::unique_lock lock(explorer_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) {
    // update() is running on the planning thread: the last command briefly, then stand still.
    ++counters_.ticks_while_planning;
    double started_s = 0.0;
    {
      std::lock_guard job_lock(job_mutex_);
      started_s = job_started_s_;
    }
    if (now_s - started_s > 1.0 && slow_logged_for_s_ != started_s) {
      slow_logged_for_s_ = started_s;  // noticed while it happens, once per step
      log_.write(now_s, "slow_planning", {{"running_s", now_s - started_s}});
    }
    if (now_s - last_explorer_command_s_ <= options_.planning_hold_s) return last_explorer_command_;
    ++counters_.ticks_stopped_for_planning;
    return {};
  }
  if (pending_pose_jump_) {
    pending_pose_jump_ = false;
    explorer_.notify_pose_jump();
  }
  // The explorer is Manual whenever a person (or the link's hold) is in charge, and resumes
  // from the new pose on hand-back.
  const bool person = driver_ != Driver::kAutonomy;
  if (person && explorer_.state() != ExplorerState::kManual) {
    explorer_.take_manual();
  } else if (!person && explorer_.state() == ExplorerState::kManual) {
    explorer_.hand_back();
  }
  note_explorer_state(now_s);
  WheelCommand command;
  if (pose_) command = explorer_.control(pose_->pose_map, pose_->stamp_s, now_s);
  // no pose yet: stand still
  last_explorer_command_ = command;
  last_explorer_command_s_ = now_s;
  return command;
}

void RobotRuntime::note_faults(double now_s) {
  // What the loop sees of its inputs and outputs, logged on change so that no fault goes
  // unnoticed in the log: the camera's frames aging past the explorer's limit, the motor link.
  const double limit_s = planning_period_s_ + frame_age_margin_s_;
  const bool camera_stale = started_ && now_s - last_frame_received_s_ > limit_s;
  if (camera_stale != camera_stale_) {
    camera_stale_ = camera_stale;
    log_.write(now_s, camera_stale ? "fault" : "recovered",
               {{"what", "camera_frames"}, {"last_frame_s", last_frame_received_s_}});
  }
  const bool link_up = motors_.link_up();
  if (link_up != motor_link_up_) {
    motor_link_up_ = link_up;
    log_.write(now_s, link_up ? "recovered" : "fault", {{"what", "motor_link"}});
  }
}

void RobotRuntime::control_tick(double now_s) {
  ++counters_.control_ticks;
  note_faults(now_s);
  if (local_teleop_) local_teleop_->update(now_s);
  const Driver driver = decide_driver();
  if (driver != driver_) {
    log_.write(now_s, "driver", {{"from", to_string(driver_)}, {"to", to_string(driver)}});
    driver_ = driver;
  }
  if (teleop_ && teleop_->link.output().goal && !goal_logged_) {
    goal_logged_ = true;
    log_.write(now_s, "unsupported", {{"what", "position_command"}, {"action", "hold"}});
  }
  const WheelCommand from_explorer = explorer_command(now_s);
  WheelCommand command;
  switch (driver_) {
    case Driver::kAutonomy:
      command = from_explorer;
      break;
    case Driver::kManual:
      command = manual_command();
      break;
    case Driver::kHold:
    case Driver::kEstop:
      break;
  }
  if (!finite(command)) {
    log_.write(now_s, "fault", {{"what", "command_not_finite"}});
    command = {};
  }
  last_command_ = command;
  if (driver_ == Driver::kEstop) {
    motors_.stop();
  } else {
    motors_.command(command);
  }
  if (command.linear_mps != 0.0 || command.angular_radps != 0.0) ++counters_.nonzero_commands;
  watch_standing(now_s);
}

void RobotRuntime::watch_standing(double now_s) {
  const ExplorerState state = status_.state;
  const bool exploring = state == ExplorerState::kExploring ||
                         state == ExplorerState::kTravelling || state == ExplorerState::kRecovering;
  const bool standing =
      driver_ == Driver::kAutonomy && exploring && last_command_ == WheelCommand{};
  if (!standing) {
    standing_since_s_ = -1.0;
    standing_help_sent_ = false;
    return;
  }
  if (standing_since_s_ < 0.0) standing_since_s_ = now_s;
  if (standing_help_sent_ || options_.standing_help_after_s <= 0.0 ||
      now_s - standing_since_s_ < options_.standing_help_after_s)
    return;
  standing_help_sent_ = true;
  ++counters_.standing_help_requests;
  if (teleop_ && pose_) {
    radio::HelpRequest request;
    request.reason = radio::HelpReason::stuck;
    request.x_m = pose_->pose_map.is_finite() ? pose_->pose_map.x_m : 0.0;
    request.y_m = pose_->pose_map.is_finite() ? pose_->pose_map.y_m : 0.0;
    teleop_->link.request_help(request);
  }
  log_.write(now_s, "help_request",
             {{"reason", "standing"},
              {"explorer_state", to_string(state)},
              {"standing_s", now_s - standing_since_s_},
              {"sent", teleop_.has_value() && pose_.has_value()}});
}

void RobotRuntime::shutdown(double now_s) {
  if (shut_down_) return;
  shut_down_ = true;
  // Motors first: STOP out on the wire before anything else is done.
  motors_.stop();
  last_command_ = {};
  motors_.service(0ms);
  // Then the planning thread (a running update() is waited for: the motors are stopped).
  {
    std::lock_guard lock(job_mutex_);
    planner_stop_ = true;
  }
  job_cv_.notify_all();
  if (planner_.joinable()) planner_.join();
  log_.write(now_s, "shutdown",
             {{"planning_steps", counters_.planning_steps},
              {"control_ticks", counters_.control_ticks},
              {"frames_received", counters_.frames_received},
              {"explorer_errors", counters_.explorer_errors},
              {"help_requests", counters_.help_requests},
              {"standing_help_requests", counters_.standing_help_requests},
              {"loop_closures", counters_.loop_closures},
              {"ticks_while_planning", counters_.ticks_while_planning},
              {"ticks_stopped_for_planning", counters_.ticks_stopped_for_planning},
              {"longest_planning_s", counters_.longest_planning_s},
              {"radio_frames_in", counters_.radio_frames_in},
              {"radio_frames_rejected", counters_.radio_frames_rejected},
              {"explored_area_m2", explorer_.output().explored_area_m2},
              {"explorer_state", to_string(explorer_.state())}});
}

}  // namespace rb5::robot
