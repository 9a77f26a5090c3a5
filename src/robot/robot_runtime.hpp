// The whole robot in one loop: sensor and pose sources in, the explorer at the planning rate,
// control() at the control rate, the teleoperation link deciding who drives, the wheel command
// out to the motors, and an event log. One thread calls step() repeatedly with the time of the
// runtime's clock (the wall clock on the robot, the simulation's clock in a simulation). With
// RuntimeOptions::planning_thread, Explorer::update() runs on its own thread (the explorer under
// a mutex, control holds the last command briefly then stops while it runs). Every adapter
// (sources, motor output, radio transport) is polled without blocking.
//
// Who drives (the TeleopStateMachine of the radio link decides; without a link, autonomy):
//  - autonomous: the explorer's command;
//  - manual: the joystick's command (the explorer is in its Manual state and keeps mapping);
//  - hold: zero; e-stop latched: STOP to the board at every tick;
//  - hand-back (autonomous again): the explorer resumes from the new pose.
// A position command (go to a point) is not supported yet: the robot holds (logged).
// The motors never run without a fresh command: the command is set once per control tick and
// the motor output expires it on its own (MotorLink command_lifetime, then the board watchdog).
#pragma once
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "config/config.hpp"
#include "explorer/explorer.hpp"
#include "radio/frame_transport.hpp"
#include "radio/robot_link.hpp"
#include "robot/event_log.hpp"
#include "robot/map_report.hpp"
#include "robot/motor_output.hpp"
#include "robot/sensor_source.hpp"

namespace rb5::robot {

struct RuntimeOptions {
  double control_period_s = 0.05;  ///< control() and the motor command [s; 0.005 .. 0.5]
  /// Explorer updates at most this often (as frames arrive, never faster) [s; 0.01 .. 60].
  double planning_period_s = 0.5;
  /// Radio frames read per step at most (a flood cannot starve the control loop) [1 .. 1000].
  int max_radio_frames_per_step = 16;
  /// Explorer::update() on its own thread, so that a slow planning step does not pause control
  /// and the motor link. Off: update() runs inside step() (deterministic, for unit tests).
  bool planning_thread = false;
  /// While an update() runs on the planning thread, control repeats the explorer's last
  /// command for at most this long after it was computed, then commands zero: the robot never
  /// drives on an old phi for longer [s; 0 .. 1].
  double planning_hold_s = 0.25;
  /// Set (and a radio link given): the explored grid and the current path go to the base
  /// station's map when the link has nothing else to send (map_report.hpp).
  std::optional<MapReportConfig> map_report;
  /// The process's allocator: blocks of at least this many bytes are mapped on their own and
  /// given back when freed, so the resident set follows what is in use, not the highest peak
  /// (allocator_settings.hpp; set once, when the runtime starts). 0: the allocator's default.
  /// [0 or 4096 .. 32 MiB]
  std::size_t mmap_threshold_bytes = 256 * 1024;
  /// Standing this long in autonomy while the explorer says it explores (Exploring, Travelling
  /// or Recovering, every command zero) sends a help request (reason stuck; logged as
  /// "help_request" with reason "standing"), once per stand: the explorer asks by itself only
  /// when no new area was seen for explorer.help_after_s (90 s), and not again where it was
  /// helped before, and a robot the safety filter holds in place meanwhile reports "exploring"
  /// to the station (docs/robot.md, "Standing after a hand-back"). 0: never. [0, or 1 .. 600 s]
  double standing_help_after_s = 20.0;
};

/// Throws std::invalid_argument naming the option out of range.
void validate(const RuntimeOptions& options);

/// The radio side: the link (pure) and the transport that moves its frames (RN2903 or UDP).
struct TeleopPorts {
  radio::RobotLink& link;
  radio::FrameTransport& transport;
};

enum class Driver { kAutonomy, kManual, kHold, kEstop };
const char* to_string(Driver driver);

struct RuntimeCounters {
  std::size_t planning_steps = 0;
  std::size_t control_ticks = 0;
  std::size_t frames_received = 0;
  std::size_t frames_skipped = 0;  ///< arrived while planning was not due, or out of order
  std::size_t frames_without_pose = 0;
  std::size_t explorer_errors = 0;  ///< update() threw (bad input): logged, motors stopped
  std::size_t loop_closures = 0;
  std::size_t help_requests = 0;
  std::size_t standing_help_requests = 0;  ///< sent by the runtime (standing_help_after_s)
  std::size_t radio_frames_in = 0;
  std::size_t radio_frames_rejected = 0;
  std::size_t radio_frames_out = 0;
  std::size_t radio_send_failures = 0;
  std::size_t nonzero_commands = 0;  ///< control ticks that sent motion
  /// Control ticks while update() ran on the planning thread (held or zero).
  std::size_t ticks_while_planning = 0;
  std::size_t ticks_stopped_for_planning = 0;  ///< of those, past planning_hold_s: zero
  double longest_planning_s = 0.0;             ///< runtime clock, handed over to collected
};

/// What the explorer did, copied on the runtime's thread (safe to read any time).
struct ExplorerStatus {
  ExplorerState state = ExplorerState::kExploring;
  double explored_area_m2 = 0.0;
  double coverage = 0.0;
};

class RobotRuntime {
 public:
  /// Throws std::invalid_argument for a bad `config` or `options`. `teleop` may be empty (no
  /// radio: autonomy drives). All references must outlive the runtime.
  RobotRuntime(const Config& config, SensorSource& sensor, PoseSource& pose, MotorOutput& motors,
               EventLog& log, RuntimeOptions options = {},
               std::optional<TeleopPorts> teleop = std::nullopt);
  ~RobotRuntime();
  RobotRuntime(const RobotRuntime&) = delete;
  RobotRuntime& operator=(const RobotRuntime&) = delete;

  /// One loop iteration at `now_s` (must not decrease; a backwards step is logged and ignored).
  /// Explorer errors are logged and stop the motors; an exception from a source (e.g. an
  /// unreadable recorded PNG) propagates: the caller logs it and calls shutdown().
  void step(double now_s);
  /// Motors stopped first (STOP sent and serviced), then the run's counters are logged.
  void shutdown(double now_s);

  Driver driver() const { return driver_; }
  const WheelCommand& last_command() const { return last_command_; }
  /// The explorer itself: with planning_thread, read it only while planning_idle().
  const Explorer& explorer() const { return explorer_; }
  const ExplorerStatus& explorer_status() const { return status_; }
  /// No update() is running or waiting to be collected (always true without planning_thread).
  bool planning_idle() const;
  /// Blocks until the planning thread has finished its step.
  void wait_planning_idle() const;
  /// Lock-step (a simulation): each planning job handed to the thread is waited for inside
  /// step(), before that step's control tick, so planning takes no simulated time and a control
  /// tick never races the job's start (runs repeat exactly). Off: planning runs freely.
  void set_lockstep_planning(bool on) { lockstep_planning_ = on; }
  /// A teleoperation source on the robot's own side (the ROS node's take-over services and
  /// teleop topic): the same state machine, rules and joystick mapping as the radio link's, fed
  /// by the caller on the runtime's thread; the runtime updates it at each control tick. With a
  /// radio link too, the more cautious decides: an e-stop of either, else manual mode of either
  /// (the radio's joystick first), else a hold of either, else autonomy. nullptr: none.
  void set_local_teleop(radio::TeleopStateMachine* teleop);
  /// Called on the planning thread before each update() (fault injection: a slow computer).
  void set_before_update(std::function<void()> hook) { before_update_ = std::move(hook); }
  const RuntimeCounters& counters() const { return counters_; }
  const std::optional<PoseSample>& latest_pose() const { return pose_; }
  /// The capture stamp of the newest frame handed to planning.
  double last_frame_stamp_s() const { return last_frame_stamp_s_; }
  /// The time of the next control tick (a loop can sleep until then).
  double next_control_s() const { return next_control_s_; }

 private:
  void poll_pose(double now_s);
  void service_radio(double now_s);
  bool lockstep_planning_ = false;
  void plan(double now_s);
  void run_update(const SensorFrame& frame, const Pose2& pose_map);
  void finish_plan(double now_s);
  void planning_loop();
  WheelCommand explorer_command(double now_s);
  void control_tick(double now_s);
  void note_faults(double now_s);
  void watch_standing(double now_s);
  Driver decide_driver();
  WheelCommand manual_command() const;
  void note_explorer_state(double now_s);
  radio::Telemetry telemetry() const;
  /// The map message due now for the base station (planning idle), or nullopt.
  std::optional<radio::Message> map_message(double now_s);

  Explorer explorer_;
  SensorSource& sensor_;
  PoseSource& pose_source_;
  MotorOutput& motors_;
  EventLog& log_;
  RuntimeOptions options_;
  std::optional<TeleopPorts> teleop_;
  radio::TeleopStateMachine* local_teleop_ = nullptr;
  std::optional<MapReporter> map_reporter_;

  std::optional<PoseSample> pose_;
  std::optional<SensorFrame> pending_frame_;
  double last_frame_stamp_s_ = -1e300;
  double last_plan_s_ = -1e300;
  double next_control_s_ = 0.0;
  double latest_now_s_ = -1e300;
  bool started_ = false;
  bool shut_down_ = false;
  Driver driver_ = Driver::kHold;
  ExplorerState explorer_state_ = ExplorerState::kExploring;
  bool goal_logged_ = false;
  WheelCommand last_command_;
  RuntimeCounters counters_;
  ExplorerStatus status_;

  // Planning thread: one job at a time. explorer_mutex_ guards explorer_ while a job runs; the
  // other fields are guarded by job_mutex_.
  std::mutex explorer_mutex_;
  mutable std::mutex job_mutex_;
  mutable std::condition_variable job_cv_;
  std::optional<SensorFrame> job_frame_;
  Pose2 job_pose_map_;
  bool job_running_ = false;
  bool job_done_ = false;
  bool planner_stop_ = false;
  std::string job_error_;
  double job_started_s_ = 0.0;
  double job_stamp_s_ = 0.0;
  std::function<void()> before_update_;
  std::thread planner_;
  bool pending_pose_jump_ = false;
  double slow_logged_for_s_ = -1.0;
  double planning_period_s_;
  double frame_age_margin_s_;
  double last_frame_received_s_ = 0.0;
  bool camera_stale_ = false;
  bool motor_link_up_ = false;
  bool radio_quiet_ = false;  ///< RobotLink::quiet() as last logged
  WheelCommand last_explorer_command_;
  double last_explorer_command_s_ = -1e300;
  double standing_since_s_ = -1.0;  ///< autonomy, exploring, every command zero since; -1: not
  bool standing_help_sent_ = false;
};

}  // namespace rb5::robot
