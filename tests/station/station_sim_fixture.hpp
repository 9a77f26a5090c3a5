// `rb5 robot --sim WORLD` and `rb5 station` in one process (station/sim_station_run.hpp, as
// `rb5 explore --station` runs them): the whole simulated robot (SimRobotRun: world, firmware
// core on a pty, RobotRuntime with its MapReporter) with its link over loopback UDP or the
// emulated RN2903 pair to the real StationProcess (web server, Station, and its radio loop
// stepped after each simulation tick, reading the simulation's clock).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sim/world_loader.hpp"
#include "station/sim_station_run.hpp"
#include "station_fixture.hpp"

namespace rb5::station::testing {

/// The station process and the simulated robot, stepped together.
class StationWithSimRobot {
 public:
  /// `max_speed`: simulated seconds per wall second at most (1000: as fast as it goes; 1 when a
  /// browser on the wall clock watches).
  /// `telemetry_interval_s`: the robot's telemetry period (shorter where a test waits for what
  /// it reports). `link`: loopback UDP (`rb5 robot --sim --station`) or the emulated RN2903 pair
  /// at SF7/125 kHz (`rb5 explore --station`).
  explicit StationWithSimRobot(const std::string& world_path, double max_speed = 1000.0,
                               double telemetry_interval_s = 2.0,
                               SimStationLinkKind link = SimStationLinkKind::udp) {
    sim::WorldLoadOptions load;
    load.robot = core_.robot;
    world_ = std::make_unique<sim::World>(sim::load_world(world_path, load));
    SimStationRunOptions options;
    options.link = link;
    options.listen = "127.0.0.1:0";
    options.users = {
        {kAlice.name, kAlice.right, hash_password(kAlice.password, ScryptCost{10, 8, 1})}};
    options.paths = {std::string(RB5_SOURCE_DIR) + "/web/station", StationFixture::vendor_dir()};
    options.joystick_hold_s = 5.0;  // of simulated time: the tests send the stick again before
    options.run.max_time_s = 600.0;
    options.run.max_speed = max_speed;
    options.run.work_dir = dir_.path().string();
    options.run.telemetry_interval_s = telemetry_interval_s;
    options.run.trajectory_period_s = 0.05;  // the true pose at the moments a test names
    log_ = std::make_unique<robot::EventLog>(&events_, 0);
    sim_ = std::make_unique<SimStationRun>(*world_, core_, options, *log_);
    process_ = &sim_->station();
    run_ = &sim_->robot();
  }
  ~StationWithSimRobot() { sim_->shutdown(); }

  /// The station's clock: the simulation's [s].
  double sim_now_s() const { return sim_->now_s(); }
  /// The run's time (run_->time_s()) as of the last step run_until() made: safe on any thread
  /// [s]. (Not the ManualClock: radio threads held past their guard move it ahead.)
  double run_time_s() const { return time_s_.load(); }
  /// Steps the robot and the station's radio until `condition` or `max_s` simulated seconds.
  bool run_until(const std::function<bool()>& condition, double max_s) {
    const double end_s = run_->time_s() + max_s;
    while (run_->time_s() < end_s) {
      if (condition()) return true;
      const bool more = sim_->step();
      time_s_ = run_->time_s();
      if (!more) return condition();
    }
    return condition();
  }
  template <typename F>
  auto with_station(F f) {
    std::lock_guard lock(process_->mutex());
    return f(process_->station());
  }
  /// `field` of every logged `event` that has it (e.g. drive_on_air's from_input_ms).
  std::vector<double> logged(const std::string& event, const std::string& field) {
    return with_station([&](Station& s) {
      std::vector<double> out;
      for (const auto& e : s.log().recent())
        if (e.value("event", "") == event && e.contains(field))
          out.push_back(e[field].get<double>());
      return out;
    });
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
  std::unique_ptr<sim::World> world_;
  std::ostringstream events_;
  std::unique_ptr<robot::EventLog> log_;
  std::unique_ptr<SimStationRun> sim_;
  StationProcess* process_ = nullptr;
  robot::SimRobotRun* run_ = nullptr;
  std::atomic<double> time_s_{0.0};
  int next_id_ = 0;
};

inline std::string world_file(const char* name) {
  return std::string(RB5_SOURCE_DIR) + "/tests/station/worlds/" + name;
}

}  // namespace rb5::station::testing
