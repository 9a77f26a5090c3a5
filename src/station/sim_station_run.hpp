// The simulated robot (`rb5 robot --sim`'s SimRobotRun: world, firmware core on a pty, runtime)
// and a real station (StationProcess: web server, Station, radio loop) in one process.
// `rb5 explore --station` runs it over the emulated RN2903 pair at the field's LoRa settings; the
// tests of `rb5 robot --sim --station` run it over loopback UDP. The station reads the
// simulation's clock and its radio loop makes one pass after each 10 ms tick (lock-step): the
// frames' time on air and the station's timeouts are simulated time, so a test may run faster
// than real time and a loaded machine slows both alike.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "robot/event_log.hpp"
#include "robot/sim_robot_run.hpp"
#include "sim/world.hpp"
#include "station/station_process.hpp"
#include "station/user_sessions.hpp"

namespace rb5::station {

/// How the simulated robot reaches the station.
enum class SimStationLinkKind {
  lora,  ///< the emulated RN2903 pair (SimRobotRun's), the station on the base module
  udp,   ///< loopback UDP (SimStationLink, as `rb5 robot --sim --station`)
};

struct SimStationRunOptions {
  SimStationLinkKind link = SimStationLinkKind::lora;
  /// The page's address:port; an empty address is localhost, port 0 any free port.
  std::string listen = "127.0.0.1:8080";
  std::vector<UserAccount> users;
  bool allow_viewers = false;
  StationPaths paths;
  /// The simulation: max_time_s, seed (the link key too), max_speed (1: real time, for a person
  /// at the page), work_dir (the pty links and the station's key file go there),
  /// telemetry_interval_s. `radio`, `station`, `scripted_person` and `radio_map` are set here.
  robot::SimRunOptions run;
  double joystick_hold_s = 0.5;  ///< the station's (station.yaml joystick_hold_s)
};

class SimStationRun {
 public:
  /// Opens both sides (the station's web server binds `listen`); throws naming what failed.
  SimStationRun(const sim::World& world, const Config& core, SimStationRunOptions options,
                robot::EventLog& log);
  ~SimStationRun();
  SimStationRun(const SimStationRun&) = delete;
  SimStationRun& operator=(const SimStationRun&) = delete;

  /// One 10 ms tick of the robot, then one pass of the station's radio loop. False once the
  /// simulation has ended.
  bool step();
  /// The robot's shutdown (motors stopped), then the station's.
  void shutdown();

  /// The station's clock: the simulation's [s].
  double now_s() const;
  robot::SimRobotRun& robot() { return *run_; }
  StationProcess& station() { return *process_; }
  /// The page's port (the one bound when listen asked for 0).
  unsigned short port() const { return process_->port(); }

 private:
  SimStationRunOptions options_;
  std::unique_ptr<StationProcess> process_;
  std::unique_ptr<robot::SimRobotRun> run_;
  std::atomic<const ManualClock*> clock_{nullptr};
};

}  // namespace rb5::station
