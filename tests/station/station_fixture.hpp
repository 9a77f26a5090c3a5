// A whole station for the tests: a station.yaml, key files and a users file in a scratch folder,
// the real StationProcess (web server + radio loop over UDP on loopback) and, on the far side of
// each UDP link, a real RobotLink on its own thread (tests/radio/link_harness.hpp).
#pragma once

#include <sys/stat.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "../radio/link_harness.hpp"
#include "../radio/test_support.hpp"
#include "radio/udp_transport.hpp"
#include "station/password_hash.hpp"
#include "station/station_config.hpp"
#include "station/station_process.hpp"
#include "web_client.hpp"

namespace rb5::station::testing {

struct TestUser {
  const char* name;
  const char* password;
  Right right;
};
inline constexpr TestUser kAlice{"alice", "alice-password", Right::drive};
inline constexpr TestUser kBob{"bob", "bob-password", Right::drive};
inline constexpr TestUser kVera{"vera", "vera-password", Right::view};

struct FixtureOptions {
  int robots = 1;  ///< ids 1, 2, ...
  bool allow_viewers = false;
  std::string extra_yaml;
  /// Set: the station uses this RN2903 (an emulator's pseudo-terminal) at SF7/500 kHz, and the
  /// test runs the robots itself.
  std::string lora_device = {};
  /// The robots' telemetry period [s] (the robot's default 2 s; shorter where a test waits
  /// for what the robot reports).
  double telemetry_interval_s = 2.0;
};

class StationFixture {
 public:
  explicit StationFixture(FixtureOptions options = {}) {
    const auto epoch = radio::testing::SteadyClock::now();
    const bool lora = !options.lora_device.empty();
    std::string yaml = std::string(lora ? "radio: rn2903\nradio_device: " + options.lora_device +
                                              "\nlora_bw_khz: 500\n"
                                        : "radio: udp\n") +
                       "listen: 127.0.0.1:0\nusers_file: users.yaml\nallow_viewers: " +
                       std::string(options.allow_viewers ? "true" : "false") + "\n" +
                       options.extra_yaml + "robots:\n";
    for (int i = 0; i < options.robots; ++i) {
      const int id = i + 1;
      const std::string key = dir_.file("robot" + std::to_string(id) + ".key");
      std::ofstream(key) << radio::testing::kTestKeyHex << "\n";
      ::chmod(key.c_str(), 0600);
      if (lora) {
        yaml += "  - id: " + std::to_string(id) + "\n    key_file: robot" + std::to_string(id) +
                ".key\n";
        continue;
      }
      robot_udp_.push_back(std::make_unique<radio::UdpTransport>(
          radio::UdpEndpointConfig{"127.0.0.1", 0, "127.0.0.1", 0}));
      yaml += "  - id: " + std::to_string(id) + "\n    key_file: robot" + std::to_string(id) +
              ".key\n    udp_bind: 127.0.0.1:0\n    udp_peer: 127.0.0.1:" +
              std::to_string(robot_udp_.back()->local_port()) + "\n";
      radio::RobotLinkConfig link;
      link.robot_id = static_cast<std::uint8_t>(id);
      link.telemetry_interval_s = options.telemetry_interval_s;
      robots_.push_back(std::make_unique<radio::testing::RobotSide>(
          *robot_udp_.back(), radio::testing::test_key(), link, epoch));
    }
    std::ofstream(dir_.file("station.yaml")) << yaml;
    const ScryptCost cheap{10, 8, 1};  // tests log in often: a cheap hash, same code path
    for (const auto& u : {kAlice, kBob, kVera})
      save_user(dir_.file("users.yaml"), {u.name, u.right, hash_password(u.password, cheap)},
                false);
    const auto config = load_station_config(dir_.file("station.yaml"));
    process_ = std::make_unique<StationProcess>(
        config, load_users(config.users_file),
        StationPaths{std::string(RB5_SOURCE_DIR) + "/web/station", vendor_dir()});
    process_->start();
    for (auto& r : robots_) r->start();
  }
  ~StationFixture() {
    for (auto& r : robots_) r->stop();
    process_->stop();
  }

  static std::string vendor_dir() {
#ifdef RB5_STATION_VENDOR_DIR
    return RB5_STATION_VENDOR_DIR;
#else
    return "";
#endif
  }
  unsigned short port() const {
    return process_->port();
  }
  radio::testing::RobotSide& robot(std::size_t i) {
    return *robots_.at(i);
  }
  StationProcess& process() {
    return *process_;
  }
  const radio::testing::ScratchDir& dir() const {
    return dir_;
  }

  /// Logs in; returns the session cookie ("" when refused).
  std::string login(const TestUser& user) {
    const auto r = request(
        port(), "POST", "/api/login",
        std::string(R"({"user":")") + user.name + R"(","password":")" + user.password + R"("})");
    return session_cookie(r);
  }
  /// `field` of every logged `event` that has it (e.g. drive_on_air's from_input_ms).
  std::vector<double> logged(const std::string& event, const std::string& field) {
    std::lock_guard lock(process_->mutex());
    std::vector<double> out;
    for (const auto& e : process_->station().log().recent())
      if (e.value("event", "") == event && e.contains(field)) out.push_back(e[field].get<double>());
    return out;
  }
  /// Whether every robot's link has a session with the station.
  bool joined() {
    std::lock_guard lock(process_->mutex());
    for (std::size_t i = 0; i < process_->station().robot_count(); ++i)
      if (!process_->station().link(i).has_session()) return false;
    return true;
  }

 private:
  radio::testing::ScratchDir dir_;
  std::vector<std::unique_ptr<radio::UdpTransport>> robot_udp_;
  std::vector<std::unique_ptr<radio::testing::RobotSide>> robots_;
  std::unique_ptr<StationProcess> process_;
};

}  // namespace rb5::station::testing
