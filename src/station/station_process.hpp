// The whole `rb5 station` program from its configuration: the transports (the base RN2903 or one
// UDP socket per robot), the Station, its radio loop and the web server, on the steady clock.
// The CLI command and the end-to-end tests build it the same way.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "radio/frame_transport.hpp"
#include "serial/serial_port.hpp"
#include "station/radio_loop.hpp"
#include "station/station.hpp"
#include "station/station_config.hpp"
#include "station/web_app.hpp"
#include "station/web_server.hpp"

namespace rb5::station {

struct StationPaths {
  std::filesystem::path web_root;    ///< web/station
  std::filesystem::path vendor_dir;  ///< node_modules holding nipplejs
};

/// The link timing over Wi-Fi (UDP): no air time to share, so drive at 20 Hz.
radio::LinkTiming wifi_link_timing();

/// How the process keeps time. The defaults are the program's; a simulation in the same process
/// (tests/station/station_robot_sim_test.cpp) runs the station on its own clock, in lock-step.
struct StationProcessOptions {
  /// The station's clock [s]; empty: the steady clock, 0 at construction.
  std::function<double()> now_s;
  /// false: no radio thread; the caller calls step_radio() (one pass, no waiting on the
  /// transports), e.g. after each simulation tick.
  bool radio_thread = true;
  /// Set, with radio rn2903: the base module behind this transport (an emulated RN2903 in the
  /// same process, `rb5 explore --station`) instead of radio_device; it must outlive the process.
  radio::FrameTransport* base_radio = nullptr;
};

class StationProcess {
 public:
  /// Opens the transports and binds the listen address; throws naming what failed.
  StationProcess(const StationFileConfig& config, std::vector<UserAccount> users,
                 const StationPaths& paths, StationProcessOptions options = {});
  ~StationProcess();
  void start();
  void stop();
  /// One pass of the radio loop (send what is due, read what came, tick), on this thread; only
  /// with radio_thread false.
  void step_radio();
  unsigned short port() const { return server_->port(); }
  /// The UDP port robot `index`'s link listens on (0 on the RN2903): where that robot sends.
  unsigned short udp_port(std::size_t index) const;
  double now_s() const;
  Station& station() { return *station_; }
  std::mutex& mutex() { return mutex_; }
  const RadioLoopStats& radio_stats() const { return loop_->stats(); }

 private:
  std::chrono::steady_clock::time_point epoch_;
  StationProcessOptions options_;
  std::unique_ptr<SerialPort> serial_;  ///< outlives the driver using it
  std::vector<std::unique_ptr<radio::FrameTransport>> transports_;
  std::unique_ptr<std::ofstream> log_file_;
  std::mutex mutex_;
  std::unique_ptr<Station> station_;
  std::unique_ptr<RadioLoop> loop_;
  std::unique_ptr<WebApp> app_;
  std::unique_ptr<WebServer> server_;
};

}  // namespace rb5::station
