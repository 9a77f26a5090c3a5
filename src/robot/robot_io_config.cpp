#include "robot/robot_io_config.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <sstream>

#include "config/config_yaml.hpp"
#include "io/file_bytes.hpp"

namespace rb5::robot {
namespace {

constexpr const char* kSection = "robot_io";

std::string key_of(const std::string& name) {
  return std::string(kSection) + "." + name;
}

template <typename T>
T scalar(const YAML::Node& node, const std::string& name, const std::string& source,
         const char* type) {
  if (!node.IsScalar()) throw ConfigError(source, key_of(name), std::string("must be ") + type);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(source, key_of(name),
                      std::string("must be ") + type + ", got '" + node.Scalar() + "'");
  }
}

void check_int(int value, int lo, int hi, const std::string& name, const std::string& source) {
  if (value < lo || value > hi) {
    throw ConfigError(source, key_of(name),
                      std::to_string(value) + " is outside [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "]");
  }
}

void check_double(double value, double lo, double hi, const std::string& name,
                  const std::string& source) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream s;
    s << value << " is outside [" << lo << ", " << hi << "]";
    throw ConfigError(source, key_of(name), s.str());
  }
}

RadioKind parse_radio(const std::string& text, const std::string& source) {
  if (text == "none") return RadioKind::kNone;
  if (text == "rn2903") return RadioKind::kRn2903;
  if (text == "udp") return RadioKind::kUdp;
  throw ConfigError(source, key_of("radio"), "must be none, rn2903 or udp, got '" + text + "'");
}

RobotIoConfig parse_io(const YAML::Node& node, const std::string& source) {
  RobotIoConfig io;
  if (!node.IsMap()) throw ConfigError(source, kSection, "must be a map of keys");
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    const YAML::Node& v = entry.second;
    if (name == "serial_device") {
      io.serial_device = scalar<std::string>(v, name, source, "a path");
    } else if (name == "serial_baud") {
      io.serial_baud = scalar<int>(v, name, source, "an integer");
    } else if (name == "radio") {
      io.radio = parse_radio(scalar<std::string>(v, name, source, "a string"), source);
    } else if (name == "radio_device") {
      io.radio_device = scalar<std::string>(v, name, source, "a path");
    } else if (name == "radio_baud") {
      io.radio_baud = scalar<int>(v, name, source, "an integer");
    } else if (name == "udp_bind") {
      io.udp_bind = scalar<std::string>(v, name, source, "address:port");
    } else if (name == "udp_peer") {
      io.udp_peer = v.IsNull() ? "" : scalar<std::string>(v, name, source, "address:port");
    } else if (name == "key_file") {
      io.key_file = scalar<std::string>(v, name, source, "a path");
    } else if (name == "robot_id") {
      io.robot_id = scalar<int>(v, name, source, "an integer");
    } else if (name == "estop_latch_file") {
      io.estop_latch_file = v.IsNull() ? "" : scalar<std::string>(v, name, source, "a path");
    } else if (name == "control_rate_hz") {
      io.control_rate_hz = scalar<double>(v, name, source, "a number");
    } else if (name == "telemetry_interval_s") {
      io.telemetry_interval_s = scalar<double>(v, name, source, "a number");
    } else if (name == "map_report") {
      io.map_report = scalar<bool>(v, name, source, "true or false");
    } else {
      throw ConfigError(source, key_of(name), "unknown key");
    }
  }
  // Validated in one place, ranges as documented in the header.
  if (io.serial_device.empty()) throw ConfigError(source, key_of("serial_device"), "is required");
  check_int(io.serial_baud, 9600, 4'000'000, "serial_baud", source);
  check_int(io.radio_baud, 9600, 921'600, "radio_baud", source);
  check_int(io.robot_id, 0, 255, "robot_id", source);
  check_double(io.control_rate_hz, 2.0, 200.0, "control_rate_hz", source);
  check_double(io.telemetry_interval_s, 0.2, 600.0, "telemetry_interval_s", source);
  if (io.radio == RadioKind::kRn2903 && io.radio_device.empty()) {
    throw ConfigError(source, key_of("radio_device"), "is required with radio: rn2903");
  }
  if (io.radio == RadioKind::kUdp) {
    parse_host_port(io.udp_bind, source, key_of("udp_bind"));
    if (!io.udp_peer.empty()) parse_host_port(io.udp_peer, source, key_of("udp_peer"));
  }
  if (io.radio != RadioKind::kNone && io.key_file.empty()) {
    throw ConfigError(source, key_of("key_file"), "is required with a radio");
  }
  return io;
}

}  // namespace

const char* to_string(RadioKind kind) {
  switch (kind) {
    case RadioKind::kNone:
      return "none";
    case RadioKind::kRn2903:
      return "rn2903";
    case RadioKind::kUdp:
      return "udp";
  }
  return "?";
}

std::optional<MapReportConfig> map_report_config(const RobotIoConfig& io) {
  if (io.radio == RadioKind::kNone || !io.map_report) return std::nullopt;
  return io.radio == RadioKind::kRn2903 ? lora_map_report() : wifi_map_report();
}

HostPort parse_host_port(const std::string& text, const std::string& source,
                         const std::string& key) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw ConfigError(source, key, "must be address:port, got '" + text + "'");
  }
  HostPort out;
  out.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || ptr != port.data() + port.size() || value > 65535) {
    throw ConfigError(source, key, "port must be 0 .. 65535, got '" + port + "'");
  }
  out.port = static_cast<unsigned short>(value);
  return out;
}

RobotFileConfig load_robot_config_yaml_string(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", std::string("YAML syntax error: ") + e.what());
  }
  if (!root.IsMap()) throw ConfigError(source, "", "must be a map of keys (robot_io is required)");
  if (!root[kSection]) throw ConfigError(source, kSection, "is required");
  RobotFileConfig out;
  out.io = parse_io(root[kSection], source);
  // The rest is the core's: its own loader checks it (unknown keys, ranges).
  YAML::Node core;
  for (const auto& entry : root) {
    if (entry.first.as<std::string>() != kSection) core[entry.first] = entry.second;
  }
  std::string core_text;
  if (core.size() > 0) {
    YAML::Emitter emitter;
    emitter << core;
    core_text = emitter.c_str();
  }
  out.core = load_config_yaml_string(core_text, source);
  return out;
}

RobotFileConfig load_robot_config_yaml(const std::string& path) {
  std::string text;
  try {
    text = io::read_file_text(path);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    throw ConfigError(path, "",
                      what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what);
  }
  return load_robot_config_yaml_string(text, path);
}

std::string to_yaml(const RobotFileConfig& config) {
  const RobotIoConfig& io = config.io;
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << kSection << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "serial_device" << YAML::Value << io.serial_device;
  e << YAML::Key << "serial_baud" << YAML::Value << io.serial_baud;
  e << YAML::Key << "radio" << YAML::Value << to_string(io.radio);
  e << YAML::Key << "radio_device" << YAML::Value << io.radio_device;
  e << YAML::Key << "radio_baud" << YAML::Value << io.radio_baud;
  e << YAML::Key << "udp_bind" << YAML::Value << io.udp_bind;
  e << YAML::Key << "udp_peer" << YAML::Value << io.udp_peer;
  e << YAML::Key << "key_file" << YAML::Value << io.key_file;
  e << YAML::Key << "robot_id" << YAML::Value << io.robot_id;
  e << YAML::Key << "estop_latch_file" << YAML::Value << io.estop_latch_file;
  e << YAML::Key << "control_rate_hz" << YAML::Value << io.control_rate_hz;
  e << YAML::Key << "telemetry_interval_s" << YAML::Value << io.telemetry_interval_s;
  e << YAML::Key << "map_report" << YAML::Value << io.map_report;
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n" + rb5::to_yaml(config.core);
}

}  // namespace rb5::robot
