// The robot program's configuration file: the exploration core's keys (docs/core.md) plus a
// `robot_io` section saying where the hardware is. Loaded here, outside the runtime, so that
// only the program (not the explorer or the runtime) links yaml-cpp. Keys (docs/robot.md):
//   robot_io:
//     serial_device: /dev/rb5-teensy   # the motor controller (required)
//     serial_baud: 115200              # 9600 .. 4000000
//     radio: none                      # none | rn2903 | udp
//     radio_device: /dev/rb5-lora      # rn2903: the module's serial port
//     radio_baud: 57600                # rn2903: 9600 .. 921600
//     udp_bind: 0.0.0.0:47000          # udp: address:port to listen on
//     udp_peer: ""                     # udp: base station address:port ("" = first authentic
//     sender) key_file: /etc/rb5/link.key      # radio != none: the shared root key (rb5 radio
//     keygen) robot_id: 1                      # 0 .. 255, as the base station's estop_latch_file:
//     /var/lib/rb5/estop  # "" = the latch is not kept across restarts control_rate_hz: 20 #
//     control() and the motor command, 2 .. 200 telemetry_interval_s: 2.0        # 0.2 .. 600 (the
//     LoRa duty cycle may stretch it)
#pragma once
#include <optional>
#include <string>

#include "config/config.hpp"
#include "robot/map_report.hpp"

namespace rb5::robot {

enum class RadioKind { kNone, kRn2903, kUdp };
const char* to_string(RadioKind kind);

struct RobotIoConfig {
  std::string serial_device;
  int serial_baud = 115200;
  RadioKind radio = RadioKind::kNone;
  std::string radio_device;
  int radio_baud = 57600;
  std::string udp_bind = "0.0.0.0:47000";
  std::string udp_peer;
  std::string key_file;
  int robot_id = 1;
  std::string estop_latch_file;
  double control_rate_hz = 20.0;
  double telemetry_interval_s = 2.0;
  /// With a radio: the explored grid and the current path go to the base station's map when the
  /// link has nothing else to send (over UDP the grid's cells, over the RN2903 the coarse 2 m
  /// summary within the airtime budget; robot/map_report.hpp, docs/station.md "The live map").
  bool map_report = true;
};

struct RobotFileConfig {
  Config core;
  RobotIoConfig io;
};

/// Throws ConfigError naming the file and the key (e.g. `robot_io.serial_baud`) for a missing
/// file, a syntax error, an unknown key, a wrong type, a value out of range or a missing required
/// key; the core's keys are checked by the core's loader.
RobotFileConfig load_robot_config_yaml(const std::string& path);
RobotFileConfig load_robot_config_yaml_string(const std::string& yaml, const std::string& source);
/// Every key, defaults included (`rb5 robot --print-config`).
std::string to_yaml(const RobotFileConfig& config);

/// What `rb5 robot` sends of its map (RuntimeOptions::map_report): nothing without a radio or
/// with map_report off; else the Wi-Fi preset over UDP, the LoRa summary over the RN2903.
std::optional<MapReportConfig> map_report_config(const RobotIoConfig& io);

/// "host:port" -> parts; throws ConfigError naming `key` when malformed.
struct HostPort {
  std::string host;
  unsigned short port = 0;
};
HostPort parse_host_port(const std::string& text, const std::string& source,
                         const std::string& key);

}  // namespace rb5::robot
