// `rb5 robot --sim WORLD`: the whole robot program against the simulator, with every real
// protocol on the wire and only the hardware simulated. One simulation thread owns the clock
// (a ManualClock) and steps, every 10 ms of simulated time: the RobotRuntime (its MotorLink on a
// pseudo-terminal), the motor firmware core on the other end of that pty (EmulatedTeensy), the
// body (moved by the board's wheel duties), and the base station's person. The radios are the
// RN2903 emulator pair (their own thread) with a real Rn2903Driver at each end, each on a
// RadioWorker thread; all of them read the simulation's clock. Planning runs on the runtime's
// planning thread; the simulation waits for each step to finish before advancing its clock
// (planning takes no simulated time, as `rb5 explore --latency 0`) unless a fault holds it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/clock.hpp"
#include "config/config.hpp"
#include "drive/motor_link.hpp"
#include "radio/base_link.hpp"
#include "radio/emulated_radio_pair.hpp"
#include "radio/robot_link.hpp"
#include "radio/udp_transport.hpp"
#include "robot/emulated_teensy.hpp"
#include "robot/event_log.hpp"
#include "robot/frame_tap.hpp"
#include "robot/map_report.hpp"
#include "robot/motor_output.hpp"
#include "robot/robot_runtime.hpp"
#include "robot/sim_base_station.hpp"
#include "robot/sim_world.hpp"
#include "serial/serial_port.hpp"
#include "sim/simulation.hpp"
#include "sim/world.hpp"

namespace rb5::robot {

/// `rb5 robot --sim WORLD --station ADDR:PORT`: the robot's link over UDP to a running
/// `rb5 station` instead of the emulated RN2903 pair and the scripted person.
struct SimStationLink {
  radio::UdpEndpointConfig udp;  ///< peer: the station's udp_bind for this robot
  radio::Key128 key{};           ///< the robot's key file (the station's key_file for it)
  std::uint8_t robot_id = 1;
  MapReportConfig map;  ///< the live map over Wi-Fi
  /// The station reads this run's clock (in the same process, stepped with it): the run may go
  /// faster than real time. False: the station is on the wall clock, max_speed must be 1.
  bool station_on_sim_clock = false;
};

struct SimRunOptions {
  double max_time_s = 1200.0;  ///< simulated time limit [s]
  std::uint64_t seed = 1;
  /// Simulated seconds per wall second at most (the radio threads need wall time to answer);
  /// 1: --realtime. [1 .. 1000]
  double max_speed = 25.0;
  bool radio = true;  ///< the RN2903 pair and the base station's person; false: autonomy only
  /// Where the pty links (ttyTEENSY) are made; must exist.
  std::string work_dir = ".";
  sim::PoseMode pose_mode = sim::PoseMode::kSlam;
  radio::ChannelConfig channel;
  double trajectory_period_s = 0.25;  ///< trajectory.csv's period [s] (0.01 .. 60)
  /// The trajectory kept in memory is at most this many samples [16 ..]: at the cap every other
  /// sample is dropped and the period doubles, so a run of any length keeps a bounded
  /// trajectory (16384 x 0.25 s = 68 min at full resolution; a 2-hour run ends at 0.5 s).
  std::size_t max_trajectory_samples = 16384;
  /// Without a radio nobody can help a stuck robot: end the run then (false: keep standing).
  bool end_when_stuck = true;
  /// The explorer done, or the person finding nothing left to explore, ends the run (false: it
  /// stands, e.g. in a soak).
  bool end_when_explored = true;
  /// Set: the link goes to a real station over UDP (a person drives from the page); `radio` is
  /// ignored and max_speed must be 1 unless the station shares the simulated clock.
  std::optional<SimStationLink> station;
  /// With `radio`: the scripted person drives the base module. False: nobody does; the caller
  /// hands base_radio() to a real station (`rb5 explore --station`, station/sim_station_run.hpp).
  bool scripted_person = true;
  /// With `radio`: what the robot sends of its map over the emulated LoRa (none: nothing; a
  /// real station listening: lora_map_report()).
  std::optional<MapReportConfig> radio_map;
  /// The robot's telemetry period over either link [s] (RobotLinkConfig; shorter in tests that
  /// wait for what it reports).
  double telemetry_interval_s = 2.0;
  /// RuntimeOptions::standing_help_after_s of the robot [s] (0: never).
  double standing_help_after_s = RuntimeOptions{}.standing_help_after_s;
};

/// The root key of the emulated RN2903 pair's link for `seed` (the robot's and the base's).
radio::Key128 sim_radio_key(std::uint64_t seed);

class SimRobotRun {
 public:
  /// Opens everything (ptys, radios, the link join starts). Throws on a bad configuration.
  SimRobotRun(const sim::World& world, const Config& core, SimRunOptions options, EventLog& log);
  ~SimRobotRun();
  SimRobotRun(const SimRobotRun&) = delete;
  SimRobotRun& operator=(const SimRobotRun&) = delete;

  /// One 10 ms tick. False once the run has ended (done, max time, nothing left).
  bool step();
  /// Motors stopped first, then the runtime's counters logged; radios stopped.
  void shutdown();
  /// metrics.json, trajectory.csv, coverage_stack.json into `out_dir` (created).
  void write_report(const std::string& out_dir) const;

  double time_s() const { return time_s_; }
  bool finished() const { return !end_reason_.empty(); }
  const std::string& end_reason() const { return end_reason_; }

  RobotRuntime& runtime() { return *runtime_; }
  SimWorld& world() { return world_; }
  EmulatedTeensy& teensy() { return teensy_; }
  MotorLink& motor_link() { return motor_link_; }
  SimBaseStation* base_station() { return base_.get(); }
  radio::Rn2903EmulatorHost* radio_host() { return radios_ ? &radios_->host() : nullptr; }
  /// The emulated RN2903 pair (null without it): a test injects raw frames from the base side.
  radio::EmulatedRadioPair* radios() { return radios_.get(); }
  /// Shows every frame the robot's radio delivered to the runtime (with the emulated pair; on
  /// the simulation's thread, in the runtime's step). Empty: none.
  void set_robot_frame_observer(FrameTap::Observer observer);
  /// The base module's worker when no scripted person uses it (scripted_person false), else null.
  radio::RadioWorker* base_radio() { return radios_ && !base_ ? &radios_->base() : nullptr; }
  /// The emulated modules' LoRa settings (a station on base_radio() must use the same).
  radio::LoraParams radio_lora() const;
  const radio::RobotLink* robot_link() const { return robot_link_.get(); }
  /// The command the board has in force now (for checks: never NaN, zero when it should be).
  WheelCommand wheel_motion() const { return teensy_.wheel_motion(); }
  const std::vector<sim::TrajectorySample>& trajectory() const { return trajectory_; }
  /// True while the simulation waits for each planning step (false: planning runs freely,
  /// e.g. while a fault makes one step slow).
  void set_lockstep_planning(bool on);
  const ManualClock& clock() const { return clock_; }
  nlohmann::json metrics() const;

 private:
  void open_radio(const Config& core);
  void open_station_link(const Config& core);
  void record_sample();
  void pace();
  /// Moves the clock to the run's time (the radios: once their threads are done at it).
  void set_clock();
  /// The board's step once the host's frames crossed the pty, then the host reads what the board
  /// wrote in it: the pty delivers asynchronously, and this makes a step see the same bytes on
  /// any machine (bounded in wall time: a lost frame resynchronises, counted).
  void step_board();
  std::uint64_t host_frames_heard() const;

  const sim::World& world_ref_;
  Config core_;
  SimRunOptions options_;
  EventLog& log_;
  ManualClock clock_;
  Clock::time_point clock_start_;
  SimWorld world_;
  EmulatedTeensy teensy_;
  MotorLink motor_link_;
  MotorLinkOutput motor_output_;

  std::unique_ptr<radio::EmulatedRadioPair> radios_;
  std::unique_ptr<FrameTap> robot_tap_;  ///< between the robot's radio worker and the runtime
  std::unique_ptr<radio::RobotLink> robot_link_;
  std::unique_ptr<radio::UdpTransport> station_udp_;  ///< options_.station
  std::unique_ptr<radio::BaseLink> base_link_;
  std::unique_ptr<SimBaseStation> base_;

  std::unique_ptr<RobotRuntime> runtime_;
  long tick_ = 0;
  long radio_hold_limits_ = 0;          ///< steps whose wait for the radio threads hit its guard
  std::uint64_t link_frames_sent_ = 0;  ///< MotorLink's frames_sent as last seen
  std::uint64_t board_frames_due_ = 0;  ///< the board's frames_heard() once those have crossed
  std::uint64_t host_frames_due_ = 0;   ///< host_frames_heard() once the board's have crossed
  long pty_waits_timed_out_ = 0;        ///< waits for the motor pty that hit their guard
  double time_s_ = 0.0;
  double next_sample_s_ = 0.0;
  double sample_period_s_ = 0.25;  ///< options_.trajectory_period_s, doubled at each thinning
  bool lockstep_planning_ = true;
  bool shut_down_ = false;
  std::string end_reason_;
  double wall_start_s_ = 0.0;
  double wall_end_s_ = 0.0;
  std::optional<double> t90_s_;
  std::optional<double> t99_s_;
  std::optional<double> distance_to_90_m_;
  std::vector<sim::TrajectorySample> trajectory_;
};

}  // namespace rb5::robot
