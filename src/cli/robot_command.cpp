// `rb5 robot`: the robot-side program (docs/robot.md). Opens the motor controller, the radio
// (RN2903 or UDP) and the sources (a recording, or a ROS graph with --ros), then runs
// RobotRuntime on the wall clock (ROS time with --ros) until SIGINT/SIGTERM
// (or --duration, or the end of a --replay recording): motors stopped first on the way out.
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>

#include "cli/commands.hpp"
#include "drive/motor_link.hpp"
#include "radio/estop_latch_file.hpp"
#include "radio/key_file.hpp"
#include "radio/rn2903_driver.hpp"
#include "radio/udp_transport.hpp"
#include "robot/recorded_source.hpp"
#include "robot/robot_io_config.hpp"
#include "robot/robot_runtime.hpp"
#include "robot/sim_robot_run.hpp"
#include "serial/serial_port.hpp"
#include "sim/run_report.hpp"
#include "sim/world_loader.hpp"
#include "sim/world_paths.hpp"
#if RB5_WITH_ROS
#include "robot/ros_robot_io.hpp"
#endif

namespace rb5::cli {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal) {
  g_stop_signal = signal;
}

struct RobotArgs {
  std::string config_path;
  bool print_config = false;
  std::string replay_dir;
  bool ros = false;
  std::string out_dir;
  double duration_s = 0.0;
  std::string sim_world;
  bool realtime = false;
  bool no_radio = false;
  std::uint64_t seed = 1;
  double speed = 25.0;
  std::string station;  ///< --sim --station ADDR:PORT: the station's udp_bind for this robot
  std::string station_bind = "127.0.0.1:0";
  std::string key_file;
  int robot_id = 1;
};

struct RadioPorts {
  std::unique_ptr<SerialPort> lora_port;  ///< outlives the driver using it
  std::unique_ptr<radio::FrameTransport> transport;
};

RadioPorts open_radio(const robot::RobotIoConfig& io, const std::string& source) {
  RadioPorts ports;
  if (io.radio == robot::RadioKind::kRn2903) {
    ports.lora_port = std::make_unique<SerialPort>();
    ports.lora_port->open({io.radio_device, io.radio_baud});
    auto driver =
        std::make_unique<radio::Rn2903Driver>(*ports.lora_port, radio::Rn2903DriverConfig{});
    driver->start();
    ports.transport = std::move(driver);
  } else if (io.radio == robot::RadioKind::kUdp) {
    const auto bind = robot::parse_host_port(io.udp_bind, source, "robot_io.udp_bind");
    radio::UdpEndpointConfig udp;
    udp.bind_address = bind.host;
    udp.bind_port = bind.port;
    if (!io.udp_peer.empty()) {
      const auto peer = robot::parse_host_port(io.udp_peer, source, "robot_io.udp_peer");
      udp.peer_address = peer.host;
      udp.peer_port = peer.port;
    }
    ports.transport = std::make_unique<radio::UdpTransport>(udp);
  }
  return ports;
}

void print_status(double now_s, const robot::RobotRuntime& runtime, const MotorLink& motors) {
  const auto& status = motors.latest_status();
  std::fprintf(stderr,
               "\r[%7.1f s] driver %-8s explorer %-10s explored %7.1f m2  motor link %-4s"
               "  battery %5.2f V ",
               now_s, robot::to_string(runtime.driver()),
               to_string(runtime.explorer_status().state),
               runtime.explorer_status().explored_area_m2, motors.link_up() ? "up" : "DOWN",
               status ? status->battery_mv / 1000.0 : 0.0);
}

// `--sim WORLD`: the same runtime with the simulator as its world, the firmware core on a pty as
// its Teensy and the RN2903 emulator pair as its radios (robot/sim_robot_run.hpp).
void run_sim(const RobotArgs& a) {
  Config core;
  if (!a.config_path.empty()) core = robot::load_robot_config_yaml(a.config_path).core;
  std::string work_dir = a.out_dir;
  if (work_dir.empty()) {
    char tmpl[] = "/tmp/rb5-robot-sim-XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) throw std::runtime_error("cannot make a folder in /tmp");
    work_dir = tmpl;
  } else {
    sim::prepare_output_folder(work_dir);
  }
  sim::WorldLoadOptions load;
  load.robot = core.robot;
  const std::string world_path = sim::resolve_world_path(a.sim_world);
  const sim::World world = sim::load_world(world_path, load);
  std::ofstream log_file;
  std::ostream* log_out = &std::cout;
  if (!a.out_dir.empty()) {
    const auto path = std::filesystem::path(a.out_dir) / "events.jsonl";
    log_file.open(path);
    if (!log_file) throw std::runtime_error(path.string() + ": cannot open for writing");
    log_out = &log_file;
  }
  robot::EventLog log(log_out, 0);
  robot::SimRunOptions options;
  options.max_time_s = a.duration_s > 0.0 ? a.duration_s : 1200.0;
  options.seed = a.seed;
  options.max_speed = a.realtime ? 1.0 : a.speed;
  options.radio = !a.no_radio;
  options.work_dir = work_dir;
  if (!a.station.empty()) {
    // A person at a running `rb5 station` drives this robot over UDP (docs/station.md).
    if (a.key_file.empty()) throw std::runtime_error("rb5 robot --sim --station needs --key FILE");
    const auto split = [](const std::string& text, const char* what) {
      const auto colon = text.rfind(':');
      if (colon == std::string::npos || colon + 1 == text.size() ||
          text.find_first_not_of("0123456789", colon + 1) != std::string::npos ||
          text.size() - colon > 6)
        throw std::runtime_error(std::string("rb5 robot: ") + what +
                                 " must be address:port, got '" + text + "'");
      const unsigned long port = std::stoul(text.substr(colon + 1));
      if (port > 65535) throw std::runtime_error(std::string("rb5 robot: ") + what + ": bad port");
      return std::make_pair(text.substr(0, colon), static_cast<unsigned short>(port));
    };
    robot::SimStationLink link;
    std::tie(link.udp.peer_address, link.udp.peer_port) = split(a.station, "--station");
    std::tie(link.udp.bind_address, link.udp.bind_port) = split(a.station_bind, "--udp-bind");
    link.key = radio::load_key_file(a.key_file);
    link.robot_id = static_cast<std::uint8_t>(a.robot_id);
    options.station = link;
    options.max_speed = 1.0;  // the station and the person run on the wall clock
  }
  std::fprintf(stderr, "rb5 robot --sim %s (%s), seed %llu, %s, pty links in %s\n",
               world.name.c_str(), world_path.c_str(), static_cast<unsigned long long>(a.seed),
               a.realtime ? "real time" : "simulated clock", work_dir.c_str());
  robot::SimRobotRun run(world, core, options, log);
  auto next_status = std::chrono::steady_clock::now();
  while (!g_stop_signal && run.step()) {
    if (std::chrono::steady_clock::now() >= next_status) {
      next_status += std::chrono::seconds(1);
      print_status(run.time_s(), run.runtime(), run.motor_link());
      // Two different measures (docs/station.md, "Coverage: two measures"): the simulator's
      // truth of the reachable space, and the robot's own estimate of the boundary V that its
      // telemetry (and so the station's page) reports.
      const double estimate = run.runtime().explorer_status().coverage;  // NaN without V
      std::fprintf(stderr, " coverage: truth %5.1f %%, robot's estimate (of V) %5.1f %%",
                   100.0 * run.world().coverage(),
                   std::isfinite(estimate) ? 100.0 * estimate : 0.0);
    }
  }
  if (g_stop_signal) log.write(run.time_s(), "signal", {{"signal", int(g_stop_signal)}});
  run.shutdown();
  if (!a.out_dir.empty()) run.write_report(a.out_dir);
  const nlohmann::json m = run.metrics();
  std::fprintf(stderr,
               "\nrb5 robot --sim: %s after %.1f s simulated (%.1f s wall): coverage %.1f %%, "
               "%d collisions, %d interventions over LoRa\n",
               m["end_reason"].get<std::string>().c_str(), run.time_s(),
               m["wall_time_s"].get<double>(), 100.0 * m["coverage"].get<double>(),
               m["collisions"].get<int>(), m["interventions"].get<int>());
}

void run(const RobotArgs& a) {
  // Installed before any setup: a SIGTERM while the links open (slow on a loaded computer) ends
  // the run cleanly at its first step, with motors stopped and files written, instead of killing
  // the process mid-setup.
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  if (!a.sim_world.empty()) {
    run_sim(a);
    return;
  }
  if (a.config_path.empty()) throw std::runtime_error("rb5 robot: --config is required");
  const robot::RobotFileConfig file = robot::load_robot_config_yaml(a.config_path);
  if (a.print_config) {
    std::printf("%s", robot::to_yaml(file).c_str());
    return;
  }
  if (a.replay_dir.empty() == !a.ros) {
    throw std::runtime_error(
        "rb5 robot: give one sensor source: --replay DIR (a recording) or --ros (the RealSense "
        "driver and RTAB-Map on a ROS 1 graph)");
  }
  Config core = file.core;
  std::optional<robot::Recording> recording;
#if RB5_WITH_ROS
  std::unique_ptr<robot::RosRobotIo> ros_io;
  if (a.ros) {
    // The camera's intrinsics, depth unit and mount come from its ROS messages and tf.
    ros_io = std::make_unique<robot::RosRobotIo>(core, file.io.serial_device,
                                                 [] { return g_stop_signal != 0; });
    validate(core, a.config_path + " with the ROS camera");
  }
#else
  if (a.ros) {
    throw std::runtime_error(
        "rb5 robot --ros: this rb5 was built without ROS 1 (RB5_ROS=OFF, or ROS not found when "
        "configured; docs/ros.md)");
  }
#endif
  if (!a.ros) {
    recording = robot::load_recording(a.replay_dir);
    // The recording's intrinsics.json describes the camera that took it: it replaces the
    // configured intrinsics and depth unit (Perception refuses frames that differ).
    core.camera.intrinsics = recording->stream.intrinsics;
    core.camera.depth_scale_m = recording->stream.depth_unit_m;
    validate(core, a.replay_dir + "/intrinsics.json");
  }

  std::ofstream log_file;
  std::ostream* log_out = &std::cout;
  if (!a.out_dir.empty()) {
    std::filesystem::create_directories(a.out_dir);
    const auto path = std::filesystem::path(a.out_dir) / "events.jsonl";
    log_file.open(path);
    if (!log_file) throw std::runtime_error(path.string() + ": cannot open for writing");
    log_out = &log_file;
  }
  // With --ros the recent events go out on rb5/events too.
  robot::EventLog log(log_out, a.ros ? 1000 : 0);

  MotorLinkOptions motor_options;
  motor_options.serial.device = file.io.serial_device;
  motor_options.serial.baud = file.io.serial_baud;
  MotorLink motors(motor_options);
  robot::MotorLinkOutput motor_output(motors);

  RadioPorts radio_ports = open_radio(file.io, a.config_path);
  std::optional<radio::EstopLatchFile> latch;
  std::unique_ptr<radio::RobotLink> link;
  std::optional<robot::TeleopPorts> teleop;
  if (radio_ports.transport) {
    if (!file.io.estop_latch_file.empty()) latch.emplace(file.io.estop_latch_file);
    radio::RobotLinkConfig link_config;
    link_config.robot_id = static_cast<std::uint8_t>(file.io.robot_id);
    link_config.telemetry_interval_s = file.io.telemetry_interval_s;
    link_config.teleop.robot = file.core.robot;
    if (latch) link_config.boot = latch->load();
    if (file.io.radio == robot::RadioKind::kRn2903) {
      link_config.lora = radio::LoraAirtime{radio::LoraParams{}, radio::TxPolicy{}};
    }
    link = std::make_unique<radio::RobotLink>(radio::load_key_file(file.io.key_file), link_config,
                                              latch ? &*latch : nullptr);
    teleop.emplace(robot::TeleopPorts{*link, *radio_ports.transport});
  }

  robot::RuntimeOptions options;
  options.control_period_s = 1.0 / file.io.control_rate_hz;
  options.planning_period_s = file.core.explorer.planning_period_s;
  options.planning_thread = true;
  options.map_report = robot::map_report_config(file.io);  // the station's live map
  std::optional<robot::RecordedSensorSource> recorded_camera;
  std::optional<robot::RecordedPoseSource> recorded_pose;
  robot::SensorSource* camera = nullptr;
  robot::PoseSource* pose = nullptr;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  // The runtime's clock: the wall clock since the start, or ROS time with --ros.
  std::function<double()> clock_s = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  std::function<void(double, const robot::RobotRuntime&)> before_step = [](double, const auto&) {};
  std::function<void(double)> after_step = [](double) {};
  robot::MotorOutput* wheels = &motor_output;
  double end_s = a.duration_s > 0.0 ? a.duration_s : 1e300;
#if RB5_WITH_ROS
  if (ros_io) {
    // On ROS time, as the frames' and poses' stamps (/clock under use_sim_time).
    camera = &ros_io->sensor();
    pose = &ros_io->pose();
    clock_s = [&ros_io] { return ros_io->now_s(); };
    if (a.duration_s > 0.0) end_s = ros_io->now_s() + a.duration_s;
    before_step = [&ros_io, &options](double now_s, const robot::RobotRuntime& r) {
      if (!ros_io->ok()) g_stop_signal = SIGTERM;  // the master shut us down
      ros_io->before_step(now_s, r, options.planning_period_s);
    };
    after_step = [&ros_io](double now_s) { ros_io->after_step(now_s); };
    if (ros_io->cmd_vel_output()) wheels = ros_io->cmd_vel_output();  // ~output cmd_vel
  }
#endif
  if (recording) {
    recorded_camera.emplace(*recording);
    recorded_pose.emplace(*recording);
    camera = &*recorded_camera;
    pose = &*recorded_pose;
    // A replay ends 2 s after its last sample (the robot has stopped on stale frames by then).
    if (a.duration_s <= 0.0)
      end_s = std::max(recording->frames.back().t_s, recording->poses.back().stamp_s) + 2.0;
  }
  robot::RobotRuntime runtime(core, *camera, *pose, *wheels, log, options, teleop);
#if RB5_WITH_ROS
  if (ros_io) ros_io->attach(runtime, log, *wheels);
#endif

  double next_status_s = 0.0;
  // The status line (rewritten in place with \r) only on a terminal: under systemd stderr is the
  // journal, where it would pile up into one endless line; the events log has the same facts.
  const bool status_line = ::isatty(STDERR_FILENO) == 1;
  double now_s = 0.0;
  while (!g_stop_signal && (now_s = clock_s()) < end_s) {
    try {
      before_step(now_s, runtime);
      runtime.step(now_s);
      after_step(now_s);
    } catch (const std::exception& e) {
      // A source that fails (a bad PNG in the recording) ends the run, motors stopped first.
      log.write(now_s, "fault", {{"what", "source"}, {"error", e.what()}});
      runtime.shutdown(now_s);
      throw;
    }
    if (status_line && now_s >= next_status_s) {
      print_status(now_s, runtime, motors);
      next_status_s = now_s + 1.0;
    }
    // Sleep until the next control tick, reading the motor link meanwhile (at most 5 ms).
    const double wait_s = std::clamp(runtime.next_control_s() - clock_s(), 0.0, 0.005);
    motors.update(std::chrono::milliseconds(static_cast<int>(wait_s * 1000.0)));
  }
  if (g_stop_signal) log.write(clock_s(), "signal", {{"signal", int(g_stop_signal)}});
  runtime.shutdown(clock_s());
  // Give the STOP time on the wire (and the board time to confirm it).
  const auto stop_end = Clock::now() + std::chrono::milliseconds(200);
  while (Clock::now() < stop_end) motors.update(std::chrono::milliseconds(20));
  std::fprintf(stderr, "\n");
}

}  // namespace

void add_robot_command(CLI::App& app) {
  auto args = std::make_shared<RobotArgs>();
  auto* cmd = app.add_subcommand("robot", "run the robot: explorer, motor link and teleop link");
  cmd->add_option("--config", args->config_path,
                  "robot YAML (core keys + robot_io); required except with --sim")
      ->check(CLI::ExistingFile);
  cmd->add_option("--sim", args->sim_world,
                  "run against the simulator (a world name or YAML): the firmware core on a pty "
                  "as the Teensy, the RN2903 emulator pair as the radios, a scripted person at "
                  "the base station; on the simulation's clock");
  cmd->add_flag("--realtime", args->realtime, "--sim on the wall clock (1x)");
  cmd->add_option("--speed", args->speed, "--sim: simulated seconds per wall second at most")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--seed", args->seed, "--sim: random seed (world noise, drift, radio key)");
  cmd->add_flag("--no-radio", args->no_radio, "--sim: no radios (autonomy only, no help)");
  cmd->add_option("--station", args->station,
                  "--sim: drive from a running `rb5 station` over UDP: its udp_bind for this "
                  "robot (ADDR:PORT); real time, no scripted person");
  cmd->add_option("--udp-bind", args->station_bind,
                  "--sim --station: this robot's UDP socket (ADDR:PORT; the station's udp_peer)");
  cmd->add_option("--key", args->key_file, "--sim --station: the robot's key file");
  cmd->add_option("--robot-id", args->robot_id, "--sim --station: the robot id (0..255)")
      ->check(CLI::Range(0, 255));
  cmd->add_flag("--print-config", args->print_config, "print every key (defaults too) and exit");
  cmd->add_option("--replay", args->replay_dir,
                  "sensor and pose source: a recording folder (frames.csv, poses.csv, "
                  "intrinsics.json, depth PNGs)");
  cmd->add_flag("--ros", args->ros,
                "sensor and pose source: a ROS 1 graph (the RealSense driver's depth stream, "
                "RTAB-Map's tf; node rb5_robot, rb5_ros_node's input parameters; docs/ros.md); "
                "on ROS time. Only where rb5 was built with ROS");
  cmd->add_option("--out", args->out_dir,
                  "run folder: events.jsonl (else the events go to stdout); with --sim also "
                  "metrics.json, trajectory.csv, coverage_stack.json");
  cmd->add_option("--duration", args->duration_s,
                  "stop after this many seconds (0: until the recording ends or "
                  "SIGINT/SIGTERM; --sim: simulated, default 1200)")
      ->check(CLI::Range(0.0, 1e7));
  cmd->callback([args] { run(*args); });
}

}  // namespace rb5::cli
