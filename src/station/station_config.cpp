#include "station/station_config.hpp"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "station/password_hash.hpp"

namespace rb5::station {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& what) {
  throw StationConfigError(source + (key.empty() ? "" : ": " + key) + ": " + what);
}

template <typename T>
T scalar(const YAML::Node& node, const std::string& source, const std::string& key,
         const char* expected) {
  try {
    if (!node.IsScalar()) fail(source, key, std::string("must be ") + expected);
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(source, key, std::string("must be ") + expected);
  }
}

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / path).string();
}

StationRobotEntry parse_robot(const YAML::Node& node, const std::string& source,
                              const std::string& key, StationRadio radio,
                              const std::string& base_dir) {
  if (!node.IsMap()) fail(source, key, "must be a map with id and key_file");
  StationRobotEntry r;
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    const std::string k = key + "." + name;
    if (name == "id") {
      r.id = scalar<int>(entry.second, source, k, "an integer 0..255");
      if (r.id < 0 || r.id > 255) fail(source, k, std::to_string(r.id) + " is outside 0..255");
    } else if (name == "key_file") {
      r.key_file = resolve(scalar<std::string>(entry.second, source, k, "a path"), base_dir);
    } else if (name == "udp_bind") {
      r.udp_bind = scalar<std::string>(entry.second, source, k, "address:port");
      check_host_port(r.udp_bind, source, k);
    } else if (name == "udp_peer") {
      r.udp_peer = scalar<std::string>(entry.second, source, k, "address:port");
      check_host_port(r.udp_peer, source, k);
    } else {
      fail(source, k, "unknown key (id, key_file, udp_bind, udp_peer)");
    }
  }
  if (!node["id"]) fail(source, key + ".id", "is required");
  if (r.key_file.empty()) fail(source, key + ".key_file", "is required");
  if (radio == StationRadio::udp && r.udp_bind.empty())
    fail(source, key + ".udp_bind", "is required with radio: udp (one socket per robot)");
  return r;
}

}  // namespace

void check_host_port(const std::string& text, const std::string& source, const std::string& key) {
  const auto colon = text.rfind(':');
  bool ok = colon != std::string::npos && colon + 1 < text.size();
  if (ok) {
    const std::string port = text.substr(colon + 1);
    ok = port.find_first_not_of("0123456789") == std::string::npos && port.size() <= 5 &&
         std::stoul(port) <= 65535;
  }
  if (!ok) fail(source, key, "must be address:port, got '" + text + "'");
}

StationFileConfig parse_station_config(const std::string& yaml, const std::string& source,
                                       const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    fail(source, "", std::string("YAML syntax error: ") + e.what());
  }
  if (!root.IsMap()) fail(source, "", "must be a map of keys (robots is required)");
  StationFileConfig c;
  if (root["radio"]) {
    const auto text = scalar<std::string>(root["radio"], source, "radio", "rn2903 or udp");
    if (text == "rn2903")
      c.radio = StationRadio::rn2903;
    else if (text == "udp")
      c.radio = StationRadio::udp;
    else
      fail(source, "radio", "must be rn2903 or udp, got '" + text + "'");
  }
  for (const auto& entry : root) {
    const std::string name = entry.first.as<std::string>();
    const YAML::Node& v = entry.second;
    if (name == "radio" || name == "robots") {
      continue;
    } else if (name == "radio_device") {
      c.radio_device = scalar<std::string>(v, source, name, "a path");
    } else if (name == "radio_baud") {
      c.radio_baud = scalar<int>(v, source, name, "an integer");
    } else if (name == "lora_sf") {
      c.lora.spreading_factor = scalar<int>(v, source, name, "7..12");
    } else if (name == "lora_bw_khz") {
      c.lora.bandwidth_khz = scalar<int>(v, source, name, "125, 250 or 500");
    } else if (name == "listen") {
      c.listen = scalar<std::string>(v, source, name, "address:port");
      check_host_port(c.listen, source, name);
    } else if (name == "allow_viewers") {
      c.allow_viewers = scalar<bool>(v, source, name, "true or false");
    } else if (name == "allowed_origins") {
      if (!v.IsSequence()) fail(source, name, "must be a list of origins (https://host:port)");
      for (const auto& o : v)
        c.allowed_origins.push_back(scalar<std::string>(o, source, name, "an origin"));
    } else if (name == "users_file") {
      c.users_file = resolve(scalar<std::string>(v, source, name, "a path"), base_dir);
    } else if (name == "log_file") {
      c.log_file = resolve(scalar<std::string>(v, source, name, "a path"), base_dir);
    } else if (name == "tls_cert_file") {
      c.tls_cert_file = resolve(scalar<std::string>(v, source, name, "a path"), base_dir);
    } else if (name == "tls_key_file") {
      c.tls_key_file = resolve(scalar<std::string>(v, source, name, "a path"), base_dir);
    } else if (name == "joystick_hold_s") {
      c.joystick_hold_s = scalar<double>(v, source, name, "seconds");
      if (!(c.joystick_hold_s >= 0.1 && c.joystick_hold_s <= 5.0))
        fail(source, name, "must be 0.1 .. 5 s");
    } else if (name == "link_lost_s") {
      c.link_lost_s = scalar<double>(v, source, name, "seconds");
      if (!(c.link_lost_s > 0.0 && c.link_lost_s <= 3600.0))
        fail(source, name, "must be 0 .. 3600 s");
    } else {
      fail(source, name, "unknown key");
    }
  }
  if (c.tls_cert_file.empty() != c.tls_key_file.empty())
    fail(source, c.tls_cert_file.empty() ? "tls_cert_file" : "tls_key_file",
         "is required with " +
             std::string(c.tls_cert_file.empty() ? "tls_key_file" : "tls_cert_file") +
             " (TLS needs both)");
  if (c.radio == StationRadio::rn2903 && c.radio_device.empty())
    fail(source, "radio_device", "is required with radio: rn2903");
  if (c.radio_baud < 9600 || c.radio_baud > 921600)
    fail(source, "radio_baud", std::to_string(c.radio_baud) + " is outside 9600 .. 921600");
  if (auto e = c.lora.validate(); !e.empty()) fail(source, "lora_sf / lora_bw_khz", e);
  const YAML::Node robots = root["robots"];
  if (!robots || !robots.IsSequence() || robots.size() == 0)
    fail(source, "robots", "is required: a list of {id, key_file, ...}");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    c.robots.push_back(
        parse_robot(robots[i], source, "robots[" + std::to_string(i) + "]", c.radio, base_dir));
    for (std::size_t j = 0; j < i; ++j)
      if (c.robots[j].id == c.robots[i].id)
        fail(source, "robots[" + std::to_string(i) + "].id",
             "robot id " + std::to_string(c.robots[i].id) + " appears twice");
  }
  return c;
}

StationFileConfig load_station_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw StationConfigError(path + ": cannot read the station configuration");
  std::stringstream text;
  text << in.rdbuf();
  return parse_station_config(text.str(), path, std::filesystem::path(path).parent_path().string());
}

std::vector<UserAccount> load_users(const std::string& path) {
  std::vector<UserAccount> users;
  if (path.empty() || !std::filesystem::exists(path)) return users;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail(path, "", std::string("YAML syntax error: ") + e.what());
  }
  if (root.IsNull()) return users;
  if (!root.IsSequence()) fail(path, "", "must be a list of {name, right, password_hash}");
  for (std::size_t i = 0; i < root.size(); ++i) {
    std::string key = "[";  // (not "[" + ... + "]": GCC 12 warns -Wrestrict on that falsely)
    key += std::to_string(i);
    key += ']';
    const YAML::Node& n = root[i];
    if (!n.IsMap() || !n["name"] || !n["right"] || !n["password_hash"])
      fail(path, key, "must have name, right and password_hash");
    UserAccount u;
    u.name = scalar<std::string>(n["name"], path, key + ".name", "a name");
    const auto right =
        parse_right(scalar<std::string>(n["right"], path, key + ".right", "view or drive"));
    if (!right) fail(path, key + ".right", "must be view or drive");
    u.right = *right;
    u.password_hash =
        scalar<std::string>(n["password_hash"], path, key + ".password_hash", "a hash");
    if (auto e = check_password_hash_format(u.password_hash); !e.empty())
      fail(path, key + ".password_hash", e);
    users.push_back(std::move(u));
  }
  return users;
}

void save_user(const std::string& path, const UserAccount& user, bool replace) {
  const bool name_ok =
      !user.name.empty() && user.name.size() <= 32 &&
      user.name.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") == std::string::npos;
  if (!name_ok)
    throw StationConfigError("user name '" + user.name + "' must be 1..32 of [A-Za-z0-9._-]");
  auto users = load_users(path);
  bool found = false;
  for (auto& u : users) {
    if (u.name != user.name) continue;
    if (!replace)
      throw StationConfigError(path + ": user " + user.name +
                               " exists (use --replace to change it)");
    u = user;
    found = true;
  }
  if (!found) users.push_back(user);
  YAML::Emitter out;
  out << YAML::BeginSeq;
  for (const auto& u : users)
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << u.name << YAML::Key << "right"
        << YAML::Value << to_string(u.right) << YAML::Key << "password_hash" << YAML::Value
        << u.password_hash << YAML::EndMap;
  out << YAML::EndSeq;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f) throw StationConfigError(tmp + ": cannot write");
    f << "# rb5 station users (rb5 station adduser); passwords are scrypt hashes\n"
      << out.c_str() << "\n";
    if (!f.flush()) throw StationConfigError(tmp + ": write failed");
  }
  ::chmod(tmp.c_str(), 0600);
  std::filesystem::rename(tmp, path);
}

}  // namespace rb5::station
