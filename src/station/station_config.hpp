// `rb5 station --config station.yaml`: the file's keys (docs/station.md has the table), parsed
// and checked in one place. Errors name the file and the key.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "radio/lora_params.hpp"
#include "station/user_sessions.hpp"

namespace rb5::station {

enum class StationRadio { rn2903, udp };

struct StationRobotEntry {
  int id = 1;            ///< 0..255, as in the robot's robot_io.robot_id
  std::string key_file;  ///< the robot's root key (rb5 radio keygen), mode 0600
  std::string udp_bind;  ///< udp: this station's socket for the robot, address:port
  std::string udp_peer;  ///< udp: the robot's address:port ("": the first authentic sender)
};

struct StationFileConfig {
  StationRadio radio = StationRadio::udp;
  std::string radio_device;  ///< rn2903: the base module's serial port
  int radio_baud = 57600;
  radio::LoraParams lora;  ///< rn2903: must match the robots' (the defaults do)
  std::string listen = "127.0.0.1:8080";
  bool allow_viewers = false;
  std::vector<std::string> allowed_origins;
  std::string users_file;     ///< YAML list written by `rb5 station adduser`
  std::string log_file;       ///< "": events only in memory
  std::string tls_cert_file;  ///< PEM certificate chain; with tls_key_file: HTTPS / WSS only
  std::string tls_key_file;   ///< PEM private key (keep it mode 0600)
  std::vector<StationRobotEntry> robots;
  double joystick_hold_s = 0.5;
  double link_lost_s = 6.0;
};

class StationConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws StationConfigError "<source>: <key>: must be address:port, got '...'" unless `text`
/// is [address]:port with a port 0..65535 (an empty address: localhost for `listen`).
void check_host_port(const std::string& text, const std::string& source, const std::string& key);

/// Parses the text of a station.yaml; relative paths are taken relative to `base_dir`.
StationFileConfig parse_station_config(const std::string& yaml, const std::string& source,
                                       const std::string& base_dir);
StationFileConfig load_station_config(const std::string& path);

/// The users file: a YAML list of {name, right: view|drive, password_hash}. A missing file is
/// an empty list (then nobody can log in; viewers only if allowed).
std::vector<UserAccount> load_users(const std::string& path);
/// Adds or (with replace) replaces one user and writes the file atomically with mode 0600.
/// Throws StationConfigError when the name exists and replace is false, or the name is not
/// 1..32 characters of [A-Za-z0-9._-].
void save_user(const std::string& path, const UserAccount& user, bool replace);

}  // namespace rb5::station
