#include "robot/sim_robot_run.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "radio/airtime.hpp"
#include "radio/tx_scheduler.hpp"
#include "sim/run_report.hpp"

namespace rb5::robot {
namespace {

using namespace std::chrono_literals;

constexpr double kTickS = 0.01;  ///< the board's control tick and the body's step
/// The longest wall time a tick waits for the radio threads to release the clock: a guard, so
/// that a module that never answers still sees its reply timeout come (then 10 ms simulated per
/// this much wall).
constexpr std::chrono::milliseconds kRadioHoldLimit{1000};
/// The longest wall time a step waits for frames to cross the motor pty (a guard: a frame lost
/// with an unplugged pty never arrives).
constexpr std::chrono::milliseconds kPtyWaitLimit{200};

double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The drivers' reply timeouts in simulated time: at max_speed x the wall, 1 s simulated is a
// few tens of ms of wall, enough for a thread switch on a loaded machine (300 ms, the real
// module's setting, would be 12 ms at 25x).
radio::Rn2903DriverConfig sim_driver_config() {
  radio::Rn2903DriverConfig c;
  c.reply_timeout = 1000ms;
  c.reset_timeout = 3000ms;
  c.tx_margin = 1000ms;
  return c;
}

// The links' nonces from the run's seed, not RAND_bytes: the join's retry spread comes from the
// robot's nonce, so a random one made each run hand over at another time. A simulation only: the
// nonces' secrecy protects nothing there.
radio::NonceSource seeded_nonces(std::uint64_t seed, std::uint64_t stream) {
  return [state = seed * 0x9E3779B97F4A7C15ull + stream]() mutable {
    state += 0x9E3779B97F4A7C15ull;  // splitmix64
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
}

sim::PoseMode checked(const SimRunOptions& o) {
  if (!(o.max_time_s > 0.0 && o.max_time_s <= 1e6)) {
    throw std::invalid_argument("rb5 robot --sim: max_time_s must be in (0, 1e6] s");
  }
  if (!(o.max_speed >= 1.0 && o.max_speed <= 1000.0)) {
    throw std::invalid_argument("rb5 robot --sim: max_speed must be in [1, 1000]");
  }
  if (!(o.trajectory_period_s >= 0.01 && o.trajectory_period_s <= 60.0)) {
    throw std::invalid_argument("rb5 robot --sim: trajectory_period_s must be in [0.01, 60] s");
  }
  if (o.max_trajectory_samples < 16) {
    throw std::invalid_argument("rb5 robot --sim: max_trajectory_samples must be at least 16");
  }
  if (!std::filesystem::is_directory(o.work_dir)) {
    throw std::invalid_argument("rb5 robot --sim: work folder '" + o.work_dir +
                                "' is not a folder");
  }
  return o.pose_mode;
}

SimWorldOptions world_options(const Config& core, const SimRunOptions& o) {
  SimWorldOptions w;
  w.frame_period_s = core.explorer.planning_period_s;
  w.physics_dt_s = kTickS;
  w.pose_mode = checked(o);
  w.seed = o.seed;
  return w;
}

// As sim::Simulation does: the world's boundary is the explorer's.
Config core_for(const Config& core, const sim::World& world) {
  Config c = core;
  if (!world.boundary_map.empty()) c.explorer.boundary_map = world.boundary_map;
  return c;
}

MotorLinkOptions motor_options(const std::string& device) {
  MotorLinkOptions o;
  o.serial.device = device;
  o.reconnect_period = 250ms;
  return o;
}

}  // namespace

radio::Key128 sim_radio_key(std::uint64_t seed) {
  radio::Key128 key{};
  for (std::size_t i = 0; i < key.size(); ++i) {
    key[i] = static_cast<std::uint8_t>((seed * 2654435761u + i * 40503u) >> (i % 8));
  }
  return key;
}

radio::LoraParams SimRobotRun::radio_lora() const {
  return sim_driver_config().lora;
}

SimRobotRun::SimRobotRun(const sim::World& world, const Config& core, SimRunOptions options,
                         EventLog& log)
    : world_ref_(world),
      core_(core_for(core, world)),
      options_(std::move(options)),
      log_(log),
      clock_start_(clock_.now()),
      world_(world, core_, world_options(core_, options_)),
      teensy_((std::filesystem::path(options_.work_dir) / "ttyTEENSY").string()),
      motor_link_(motor_options(teensy_.link_path()), clock_),
      motor_output_(motor_link_) {
  if (options_.station) {
    if (options_.max_speed != 1.0 && !options_.station->station_on_sim_clock)
      throw std::invalid_argument("rb5 robot --sim with a station runs in real time (speed 1)");
    open_station_link(core_);
  } else if (options_.radio) {
    open_radio(core_);
  }
  RuntimeOptions ro;
  ro.planning_period_s = core_.explorer.planning_period_s;
  ro.planning_thread = true;
  ro.standing_help_after_s = options_.standing_help_after_s;
  std::optional<TeleopPorts> teleop;
  if (robot_link_ && station_udp_) {
    teleop.emplace(TeleopPorts{*robot_link_, *station_udp_});
    ro.map_report = options_.station->map;
  } else if (robot_link_) {
    robot_tap_ = std::make_unique<FrameTap>(radios_->robot());
    teleop.emplace(TeleopPorts{*robot_link_, *robot_tap_});
    ro.map_report = options_.radio_map;
  }
  runtime_ = std::make_unique<RobotRuntime>(core_, world_.camera(), world_.pose(), motor_output_,
                                            log_, ro, teleop);
  runtime_->set_lockstep_planning(lockstep_planning_);
  sample_period_s_ = options_.trajectory_period_s;
  trajectory_.reserve(options_.max_trajectory_samples);
  wall_start_s_ = wall_now_s();
  record_sample();
  next_sample_s_ = sample_period_s_;  // the sample at 0 is taken
}

void SimRobotRun::set_robot_frame_observer(FrameTap::Observer observer) {
  if (robot_tap_) robot_tap_->set_observer(std::move(observer));
}

void SimRobotRun::set_lockstep_planning(bool on) {
  lockstep_planning_ = on;
  runtime_->set_lockstep_planning(on);
}

SimRobotRun::~SimRobotRun() {
  shutdown();
}

void SimRobotRun::open_radio(const Config& core) {
  radio::EmulatedRadioPairConfig pair;
  pair.channel = options_.channel;
  pair.driver = sim_driver_config();
  pair.hold_limit = kRadioHoldLimit;
  radios_ = std::make_unique<radio::EmulatedRadioPair>(clock_, pair);
  clock_start_ = clock_.now();

  const radio::LoraParams lora = pair.driver.lora;
  const radio::Key128 key = sim_radio_key(options_.seed);
  radio::RobotLinkConfig rl;
  rl.robot_id = 1;
  rl.telemetry_interval_s = options_.telemetry_interval_s;
  rl.teleop.robot = core.robot;
  rl.lora = radio::LoraAirtime{lora, radio::TxPolicy{}};
  robot_link_ =
      std::make_unique<radio::RobotLink>(key, rl, nullptr, seeded_nonces(options_.seed, 1));
  if (!options_.scripted_person) return;  // the caller's station takes the base module
  radio::BaseLinkConfig bl;
  bl.robot_id = 1;
  bl.timing = radio::lora_link_timing(lora, radio::TxPolicy{});
  bl.lora = radio::LoraAirtime{lora, radio::TxPolicy{}};
  base_link_ = std::make_unique<radio::BaseLink>(key, bl, seeded_nonces(options_.seed, 2));
  base_ =
      std::make_unique<SimBaseStation>(*base_link_, radios_->base(), world_, sim::OperatorConfig{});
}

void SimRobotRun::open_station_link(const Config& core) {
  station_udp_ = std::make_unique<radio::UdpTransport>(options_.station->udp);
  radio::RobotLinkConfig rl;  // no LoRa: the UDP link's 8-byte MIC, as the station expects
  rl.robot_id = options_.station->robot_id;
  rl.telemetry_interval_s = options_.telemetry_interval_s;
  rl.teleop.robot = core.robot;
  robot_link_ = std::make_unique<radio::RobotLink>(options_.station->key, rl);
  clock_start_ = clock_.now();
}

void SimRobotRun::set_clock() {
  const Clock::time_point t = clock_start_ + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(time_s_));
  if (radios_) {
    // A radio thread in a serial exchange (or with a frame queued or just received) holds the
    // clock: those take no simulated time, whatever the wall time a loaded machine gives the
    // thread; the modules act at `t` and what they received is queued before anyone reads it.
    if (!radios_->advance_to(t)) ++radio_hold_limits_;
  } else {
    clock_.set(t);
  }
}

void SimRobotRun::pace() {
  // Simulated time may run at most max_speed x the wall (the radio threads work in wall time).
  const double wall_due_s = wall_start_s_ + time_s_ / options_.max_speed;
  const double ahead_s = wall_due_s - wall_now_s();
  if (ahead_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead_s));
}

bool SimRobotRun::step() {
  if (finished() || shut_down_) return false;
  set_clock();
  runtime_->step(time_s_);
  step_board();
  world_.advance(teensy_.wheel_motion(), time_s_, kTickS);
  if (base_) base_->step(time_s_);
  ++tick_;
  time_s_ = static_cast<double>(tick_) * kTickS;
  const double c = world_.coverage();
  if (!t90_s_ && c >= 0.90) {
    t90_s_ = time_s_;
    distance_to_90_m_ = world_.distance_m();
  }
  if (!t99_s_ && c >= 0.99) t99_s_ = time_s_;
  if (time_s_ + 1e-9 >= next_sample_s_) {
    record_sample();
    next_sample_s_ += sample_period_s_;
  }
  if (options_.end_when_explored && runtime_->explorer_status().state == ExplorerState::kDone) {
    end_reason_ = "done";
  } else if (options_.end_when_explored && base_ && base_->nothing_left()) {
    end_reason_ = "nothing_left";
  } else if (!robot_link_ && options_.end_when_stuck &&
             runtime_->explorer_status().state == ExplorerState::kStuck) {
    end_reason_ = "stuck_without_radio";  // nobody to ask for help
  } else if (time_s_ >= options_.max_time_s) {
    end_reason_ = "max_time";
  }
  pace();
  if (finished()) {
    wall_end_s_ = wall_now_s();
    record_sample();
  }
  return !finished();
}

std::uint64_t SimRobotRun::host_frames_heard() const {
  const MotorLinkStats& st = motor_link_.stats();
  return st.status_received + st.unexpected + st.rx.errors();
}

void SimRobotRun::step_board() {
  const auto now_ms = static_cast<std::uint32_t>(std::lround(time_s_ * 1000.0));
  const std::uint64_t sent = motor_link_.stats().frames_sent;
  board_frames_due_ += sent - link_frames_sent_;
  link_frames_sent_ = sent;
  if (!teensy_.plugged()) board_frames_due_ = teensy_.frames_heard();  // written into nothing
  const std::uint64_t written0 = teensy_.frames_written();
  if (!teensy_.step(now_ms, board_frames_due_, kPtyWaitLimit)) ++pty_waits_timed_out_;
  // A frame lost on the way (the pty closed under it) or the board counting a stray delimiter:
  // from here on, what the board has.
  board_frames_due_ = teensy_.frames_heard();
  if (!motor_link_.connected() || !teensy_.plugged()) {
    host_frames_due_ = host_frames_heard();
    return;
  }
  host_frames_due_ += teensy_.frames_written() - written0;
  const auto until = std::chrono::steady_clock::now() + kPtyWaitLimit;
  while (host_frames_heard() < host_frames_due_ && motor_link_.connected()) {
    if (std::chrono::steady_clock::now() >= until) {
      ++pty_waits_timed_out_;
      break;
    }
    motor_link_.update(1ms);  // reads STATUS at this step's time, as the next step would
  }
  host_frames_due_ = host_frames_heard();
}

void SimRobotRun::shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  if (wall_end_s_ == 0.0) wall_end_s_ = wall_now_s();
  runtime_->shutdown(time_s_);
  // The STOP reaches the board (and the board drives it) before the radios go.
  for (int i = 0; i < 5; ++i) {
    time_s_ += kTickS;
    clock_.set(clock_start_ +
               std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(time_s_)));
    motor_link_.update(0ms);
    teensy_.step(static_cast<std::uint32_t>(std::lround(time_s_ * 1000.0)));
  }
  if (radios_) radios_->stop();
}

void SimRobotRun::record_sample() {
  sim::TrajectorySample s;
  s.time_s = time_s_;
  s.true_map = world_.true_pose();
  s.slam_map = world_.slam_pose();
  s.coverage = world_.coverage();
  s.distance_m = world_.distance_m();
  s.state = runtime_ ? runtime_->explorer_status().state : ExplorerState::kExploring;
  s.manual = runtime_ && runtime_->driver() == Driver::kManual;
  if (trajectory_.size() >= options_.max_trajectory_samples) {
    // Bounded memory on a long run: every other sample goes, the period doubles.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < trajectory_.size(); i += 2) trajectory_[kept++] = trajectory_[i];
    trajectory_.resize(kept);
    sample_period_s_ *= 2.0;
  }
  trajectory_.push_back(s);
}

nlohmann::json SimRobotRun::metrics() const {
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  const RuntimeCounters& rc = runtime_->counters();
  nlohmann::json collisions = nlohmann::json::array();
  for (const SimCollision& c : world_.collision_log()) {
    collisions.push_back({{"time_s", c.t_s},
                          {"true_map", {c.true_map.x_m, c.true_map.y_m, c.true_map.yaw_rad}},
                          {"motion", {c.motion.linear_mps, c.motion.angular_radps}}});
  }
  nlohmann::json interventions = nlohmann::json::array();
  int count = 0;
  if (base_) {
    for (const SimIntervention& iv : base_->interventions()) {
      ++count;
      interventions.push_back({{"start_s", iv.start_s},
                               {"end_s", iv.end_s},
                               {"driven_m", iv.driven_m},
                               {"gave_up", iv.gave_up},
                               {"over", "lora"}});
    }
  }
  const auto& ms = motor_link_.stats();
  nlohmann::json m = {
      {"world", world_ref_.name},
      {"planner", "rb5"},
      {"program", "rb5 robot --sim"},
      {"end_reason", end_reason_.empty() ? "stopped" : end_reason_},
      {"coverage", world_.coverage()},
      {"reachable_free_cells", world_.reachable().free_cells},
      {"collisions", world_.collisions()},
      {"collision_log", collisions},
      {"interventions", count},
      {"intervention_log", interventions},
      {"stuck_events", rc.help_requests},
      {"standing_help_requests", rc.standing_help_requests},
      {"loop_closures", world_.loop_closures()},
      {"distance_m", world_.distance_m()},
      {"sim_time_s", time_s_},
      {"wall_time_s", wall_end_s_ - wall_start_s_},
      {"t90_s", opt(t90_s_)},
      {"t99_s", opt(t99_s_)},
      {"distance_to_90_m", opt(distance_to_90_m_)},
      {"interventions_per_hour", time_s_ > 0.0 ? count * 3600.0 / time_s_ : 0.0},
      {"planning_steps", rc.planning_steps},
      {"final_pose_error_m", world_.pose_error_m()},
      {"explored_area_m2", runtime_->explorer_status().explored_area_m2},
      {"runtime",
       {{"control_ticks", rc.control_ticks},
        {"frames_received", rc.frames_received},
        {"explorer_errors", rc.explorer_errors},
        {"ticks_while_planning", rc.ticks_while_planning},
        {"ticks_stopped_for_planning", rc.ticks_stopped_for_planning},
        {"longest_planning_s", rc.longest_planning_s},
        {"radio_frames_in", rc.radio_frames_in},
        {"radio_frames_rejected", rc.radio_frames_rejected},
        {"radio_frames_out", rc.radio_frames_out}}},
      {"motor_link",
       {{"frames_sent", ms.frames_sent},
        {"status_received", ms.status_received},
        {"opens", ms.opens},
        {"disconnects", ms.disconnects},
        {"commands_expired", ms.commands_expired},
        {"board_watchdog_trips", teensy_.watchdog_trips()},
        {"pty_waits_timed_out", pty_waits_timed_out_},
        {"wheels_driven_now", teensy_.moving()}}},
  };
  if (robot_link_) {
    m["radio"] = {{"robot_sessions", robot_link_->stats().sessions},
                  {"robot_accepted", robot_link_->stats().accepted},
                  {"robot_rejected", robot_link_->stats().rejected}};
  }
  if (base_) {  // the scripted person's side of the emulated pair
    m["radio"]["base_drive_frames"] = base_link_->drive_frames_sent();
    m["radio"]["help_requests_heard"] = base_->help_requests();
  }
  if (radios_) {
    const radio::RadioWorker& robot_radio = radios_->robot();
    const radio::RadioWorker& base_radio = radios_->base();
    m["radio"].update(
        nlohmann::json{{"hold_limits_hit", radio_hold_limits_},
                       {"robot_radio_sent", robot_radio.stats().sent},
                       {"robot_radio_send_failures", robot_radio.stats().send_failures},
                       {"robot_radio_received", robot_radio.stats().received},
                       {"base_radio_sent", base_radio.stats().sent},
                       {"base_radio_send_failures", base_radio.stats().send_failures},
                       {"base_radio_received", base_radio.stats().received},
                       {"base_radio_dropped_outgoing", base_radio.stats().dropped_outgoing}});
    for (const int node : {radio::EmulatedRadioPair::kRobot, radio::EmulatedRadioPair::kBase}) {
      const radio::Rn2903Stats& d = radios_->driver(node).stats();
      m["radio"][node == radio::EmulatedRadioPair::kRobot ? "robot_driver" : "base_driver"] = {
          {"frames_sent", d.frames_sent},
          {"frames_received", d.frames_received},
          {"tx_failures", d.tx_failures},
          {"timeouts", d.timeouts},
          {"busy_replies", d.busy_replies},
          {"unexpected_lines", d.unexpected_lines},
          {"stray_async_lines", d.stray_async_lines},
          {"resets", d.resets}};
    }
  }
  return m;
}

void SimRobotRun::write_report(const std::string& out_dir) const {
  sim::prepare_output_folder(out_dir);
  const std::filesystem::path dir(out_dir);
  sim::write_checked_file(dir / "metrics.json", metrics().dump(2) + "\n");
  sim::write_checked_file(dir / "trajectory.csv", sim::trajectory_csv(trajectory_));
  nlohmann::json stack = nlohmann::json::array();
  if (runtime_->planning_idle()) {
    for (const auto& e : runtime_->explorer().coverage_stack()) {
      stack.push_back({{"time_s", e.time_s},
                       {"pose_map", {e.pose_map.x_m, e.pose_map.y_m, e.pose_map.yaw_rad}},
                       {"phi", sim::path_json(e.phi)}});
    }
  }
  sim::write_checked_file(dir / "coverage_stack.json", stack.dump(1) + "\n");
}

}  // namespace rb5::robot
