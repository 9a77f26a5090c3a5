// The whole `rb5 station` program from its configuration: the transports (the base RN2903 or one
// UDP socket per robot), the Station, its radio loop and the web server, on the steady clock.
// The CLI command and the end-to-end tests build it the same way.
#pragma once

#include <chrono>
#include <filesystem>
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

class StationProcess {
 public:
  /// Opens the transports and binds the listen address; throws naming what failed.
  StationProcess(const StationFileConfig& config, std::vector<UserAccount> users,
                 const StationPaths& paths);
  ~StationProcess();
  void start();
  void stop();
  unsigned short port() const { return server_->port(); }
  double now_s() const;
  Station& station() { return *station_; }
  std::mutex& mutex() { return mutex_; }
  const RadioLoopStats& radio_stats() const { return loop_->stats(); }

 private:
  std::chrono::steady_clock::time_point epoch_;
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
