// `rb5 robot --sim WORLD` and `rb5 station` in one process: the whole simulated robot
// (SimRobotRun: world, firmware core on a pty, RobotRuntime with its MapReporter) with its link
// over loopback UDP to the real StationProcess (web server, Station, and its radio loop stepped
// after each simulation tick, reading the simulation's clock).
#pragma once

#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "robot/sim_robot_run.hpp"
#include "sim/world_loader.hpp"
#include "station_fixture.hpp"

namespace rb5::station::testing {

/// The station process and the simulated robot, stepped together.
class StationWithSimRobot {
 public:
  /// `max_speed`: simulated seconds per wall second at most (1000: as fast as it goes; 1 when a
  /// browser on the wall clock watches).
  /// `telemetry_interval_s`: the robot's telemetry period (shorter where a test waits for what
  /// it reports).
  explicit StationWithSimRobot(const std::string& world_path, double max_speed = 1000.0,
                               double telemetry_interval_s = 2.0) {
    const std::string key = dir_.file("robot1.key");
    std::ofstream(key) << radio::testing::kTestKeyHex << "\n";
    ::chmod(key.c_str(), 0600);
    // The stick holds 5 s of simulated time: the test sends it again well before.
    std::ofstream(dir_.file("station.yaml"))
        << "radio: udp\nlisten: 127.0.0.1:0\nusers_file: users.yaml\njoystick_hold_s: 5\n"
           "robots:\n  - {id: 1, key_file: robot1.key, udp_bind: 127.0.0.1:0}\n";
    save_user(dir_.file("users.yaml"),
              {kAlice.name, kAlice.right, hash_password(kAlice.password, ScryptCost{10, 8, 1})},
              false);
    const auto config = load_station_config(dir_.file("station.yaml"));
    StationProcessOptions process_options;
    process_options.now_s = [this] { return sim_now_s(); };
    process_options.radio_thread = false;
    process_ = std::make_unique<StationProcess>(
        config, load_users(config.users_file),
        StationPaths{std::string(RB5_SOURCE_DIR) + "/web/station", StationFixture::vendor_dir()},
        process_options);
    process_->start();

    sim::WorldLoadOptions load;
    load.robot = core_.robot;
    world_ = std::make_unique<sim::World>(sim::load_world(world_path, load));
    robot::SimRunOptions options;
    options.max_time_s = 600.0;
    options.max_speed = max_speed;
    options.work_dir = dir_.path().string();
    robot::SimStationLink link;
    link.udp = {"127.0.0.1", 0, "127.0.0.1", process_->udp_port(0)};
    link.key = radio::testing::test_key();
    link.station_on_sim_clock = true;
    link.telemetry_interval_s = telemetry_interval_s;
    options.station = link;
    log_ = std::make_unique<robot::EventLog>(&events_, 0);
    run_ = std::make_unique<robot::SimRobotRun>(*world_, core_, options, *log_);
    clock_ = &run_->clock();
  }
  ~StationWithSimRobot() {
    process_->stop();
    run_.reset();
  }

  /// The station's clock: the simulation's [s] (1000 at its start, as the ManualClock's).
  double sim_now_s() const {
    const ManualClock* clock = clock_.load();
    return clock ? std::chrono::duration<double>(clock->now().time_since_epoch()).count() : 1000.0;
  }
  /// Steps the robot and the station's radio until `condition` or `max_s` simulated seconds.
  bool run_until(const std::function<bool()>& condition, double max_s) {
    const double end_s = run_->time_s() + max_s;
    while (run_->time_s() < end_s) {
      if (condition()) return true;
      if (!run_->step()) return condition();
      process_->step_radio();
    }
    return condition();
  }
  template <typename F>
  auto with_station(F f) {
    std::lock_guard lock(process_->mutex());
    return f(process_->station());
  }
  /// Sends `message` on the WebSocket and returns the station's reply to it (type result or
  /// error with its id; pushes in between are skipped).
  nlohmann::json ask(WsClient& ws, nlohmann::json message) {
    message["id"] = ++next_id_;
    ws.send_text(message.dump());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < deadline) {
      const auto text = ws.next(std::chrono::seconds(10));
      if (!text) break;
      const auto reply = nlohmann::json::parse(*text, nullptr, false);
      if (reply.value("id", -1) == next_id_ &&
          (reply.value("type", "") == "result" || reply.value("type", "") == "error"))
        return reply;
    }
    return {{"type", "error"}, {"error", "no reply"}};
  }

  Config core_;
  radio::testing::ScratchDir dir_;
  std::unique_ptr<StationProcess> process_;
  std::unique_ptr<sim::World> world_;
  std::ostringstream events_;
  std::unique_ptr<robot::EventLog> log_;
  std::unique_ptr<robot::SimRobotRun> run_;
  std::atomic<const ManualClock*> clock_{nullptr};
  int next_id_ = 0;
};

inline std::string world_file(const char* name) {
  return std::string(RB5_SOURCE_DIR) + "/tests/station/worlds/" + name;
}

}  // namespace rb5::station::testing
