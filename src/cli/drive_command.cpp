// `rb5 drive`: bring-up tool for the motor controller. Sends a body velocity (or per-side duty)
// for a duration, or a stop, and prints the board's STATUS stream as JSON lines.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli/commands.hpp"
#include "cli/option_checks.hpp"
#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "drive/motor_link.hpp"

namespace rb5::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_sigint(int) {
  g_interrupted = 1;
}

nlohmann::json status_json(const motor::Status& s) {
  return {{"event", "status"},
          {"uptime_ms", s.uptime_ms},
          {"mode", motor::to_string(s.mode)},
          {"encoder_left", s.encoder_left},
          {"encoder_right", s.encoder_right},
          {"battery_v", s.battery_mv / 1000.0},
          {"fault_flags", s.fault_flags},
          {"target_left", s.target_left / 10000.0},
          {"target_right", s.target_right / 10000.0},
          {"output_left", s.output_left / 10000.0},
          {"output_right", s.output_right / 10000.0},
          {"last_command_seq", s.last_command_seq},
          {"watchdog_trips", s.watchdog_trips},
          {"rx_ok", s.rx_ok},
          {"rx_crc_errors", s.rx_crc_errors},
          {"rx_framing_errors", s.rx_framing_errors},
          {"rx_oversize_errors", s.rx_oversize_errors},
          {"rx_invalid", s.rx_invalid},
          {"firmware", std::to_string(s.firmware_major) + "." + std::to_string(s.firmware_minor) +
                           "." + std::to_string(s.firmware_patch)}};
}

struct DriveArgs {
  std::string port;
  int baud = 115200;
  std::optional<double> velocity_mps;
  std::optional<double> omega_radps;
  std::optional<double> left;
  std::optional<double> right;
  double duration_s = 1.0;
  bool stop = false;
  bool status = false;
  double connect_timeout_s = 2.0;
  std::string config_path;  ///< the robot's limits (robot.max_speed_mps, max_turn_rate_radps)
};

// Refuses a body velocity beyond the robot's limits before anything is sent: the board would
// only saturate it, silently, at full speed.
void check_limits(const DriveArgs& a, const RobotConfig& robot, const std::string& source) {
  const auto check = [&](const std::optional<double>& v, double limit, const char* option,
                         const char* key, const char* unit) {
    if (v && !(std::abs(*v) <= limit)) {
      char text[160];
      std::snprintf(text, sizeof text, "%s %g %s is outside the robot's limit +-%g %s (%s in %s)",
                    option, *v, unit, limit, unit, key, source.c_str());
      throw std::runtime_error(text);
    }
  };
  check(a.velocity_mps, robot.max_speed_mps, "--velocity", "robot.max_speed_mps", "m/s");
  check(a.omega_radps, robot.max_turn_rate_radps, "--omega", "robot.max_turn_rate_radps", "rad/s");
}

void run(const DriveArgs& a) {
  const Config config = a.config_path.empty() ? Config{} : load_config_yaml(a.config_path);
  check_limits(a, config.robot, a.config_path.empty() ? "the defaults" : a.config_path);
  // stdout carries the JSON stream; the link's log lines go to stderr.
  spdlog::set_default_logger(spdlog::stderr_color_mt("drive"));
  MotorLinkOptions options;
  options.serial.device = a.port;
  options.serial.baud = a.baud;
  MotorLink link(options);
  if (a.status)
    link.on_status([](const motor::Status& s) { std::cout << status_json(s).dump() << '\n'; });
  std::signal(SIGINT, on_sigint);

  using Clock = std::chrono::steady_clock;
  const auto connect_deadline = Clock::now() + std::chrono::duration<double>(a.connect_timeout_s);
  while (!link.link_up() && Clock::now() < connect_deadline && !g_interrupted) {
    link.update(std::chrono::milliseconds(20));
  }
  if (!link.link_up()) {
    char waited[32];
    std::snprintf(waited, sizeof waited, "%.1f", a.connect_timeout_s);
    throw std::runtime_error("no STATUS from the motor controller on " + a.port + " within " +
                             waited + " s (" + link.stats().last_error + ")");
  }

  const bool drive = a.velocity_mps || a.omega_radps;
  const bool sides = a.left || a.right;
  if (drive && sides)
    throw std::runtime_error("give --velocity/--omega or --left/--right, not both");
  if (drive) link.set_command({a.velocity_mps.value_or(0.0), a.omega_radps.value_or(0.0)});
  if (sides) link.set_sides(a.left.value_or(0.0), a.right.value_or(0.0));
  if (a.stop) link.stop(true);

  // Without a command and with --status only, print the stream until Ctrl-C.
  const bool forever = !drive && !sides && !a.stop && a.status;
  const auto end = Clock::now() + std::chrono::duration<double>(a.stop ? 0.3 : a.duration_s);
  while (!g_interrupted && (forever || Clock::now() < end)) {
    // A drive command lives MotorLinkOptions::command_lifetime: this loop is the planner.
    if (drive) link.set_command({a.velocity_mps.value_or(0.0), a.omega_radps.value_or(0.0)});
    if (sides) link.set_sides(a.left.value_or(0.0), a.right.value_or(0.0));
    link.update(std::chrono::milliseconds(20));
  }
  if (drive || sides) {
    // Stop explicitly rather than leaving it to the board's watchdog.
    link.stop();
    const auto stop_end = Clock::now() + std::chrono::milliseconds(300);
    while (Clock::now() < stop_end) link.update(std::chrono::milliseconds(20));
  }
  const auto& st = link.stats();
  nlohmann::json summary = {{"event", "summary"},
                            {"frames_sent", st.frames_sent},
                            {"status_received", st.status_received},
                            {"status_lost", st.status_lost},
                            {"rx_errors", st.rx.errors()},
                            {"disconnects", st.disconnects}};
  if (link.latest_status()) summary["last_status"] = status_json(*link.latest_status());
  std::cout << summary.dump() << std::endl;
}

}  // namespace

void add_drive_command(CLI::App& app) {
  auto args = std::make_shared<DriveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "drive", "Motor-controller bring-up: drive for a duration, stop, print the status stream");
  cmd->add_option("--port", args->port, "Serial device (/dev/ttyACM0, /dev/ttyTHS0, a pty)")
      ->required();
  cmd->add_option("--baud", args->baud, "Baud rate (8N1)");
  cmd->add_option("--velocity", args->velocity_mps,
                  "Forward speed [m/s], within +-robot.max_speed_mps")
      ->check(finite_in(-1e12, 1e12));
  cmd->add_option("--omega", args->omega_radps,
                  "Yaw rate [rad/s], positive = left, within +-robot.max_turn_rate_radps")
      ->check(finite_in(-1e12, 1e12));
  cmd->add_option("--left", args->left, "Left side duty, -1..1")->check(finite_in(-1.0, 1.0));
  cmd->add_option("--right", args->right, "Right side duty, -1..1")->check(finite_in(-1.0, 1.0));
  cmd->add_option("--duration", args->duration_s, "How long to drive or listen [s]")
      ->check(finite_in(0.0, 3600.0));
  cmd->add_option("--config", args->config_path,
                  "exploration-core configuration YAML (the robot's speed limits)");
  cmd->add_flag("--stop", args->stop, "Send an immediate stop");
  cmd->add_flag("--status", args->status, "Print every STATUS as a JSON line");
  cmd->add_option("--connect-timeout", args->connect_timeout_s, "Wait for the first STATUS [s]")
      ->check(finite_in(0.0, 3600.0));
  cmd->callback([args] { run(*args); });
}

}  // namespace rb5::cli
