#include "station/sim_station_run.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "radio/key_file.hpp"
#include "robot/map_report.hpp"

namespace rb5::station {
namespace {

/// The link key where the station reads it (mode 0600, as load_key_file insists).
std::string write_key_file(const std::string& dir, const radio::Key128& key) {
  const std::string path = (std::filesystem::path(dir) / "station-robot1.key").string();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const std::string text = radio::key_to_hex(key) + "\n";
  const bool ok = fd >= 0 && ::fchmod(fd, 0600) == 0 &&
                  ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  if (fd >= 0) ::close(fd);
  if (!ok) throw std::runtime_error(path + ": cannot write the simulated robot's key");
  return path;
}

}  // namespace

SimStationRun::SimStationRun(const sim::World& world, const Config& core,
                             SimStationRunOptions options, robot::EventLog& log)
    : options_(std::move(options)) {
  const radio::Key128 key = robot::sim_radio_key(options_.run.seed);
  StationFileConfig config;
  config.listen = options_.listen;
  config.allow_viewers = options_.allow_viewers;
  config.joystick_hold_s = options_.joystick_hold_s;
  config.robots.push_back({1, write_key_file(options_.run.work_dir, key), "", ""});
  StationProcessOptions process_options;
  process_options.now_s = [this] { return now_s(); };
  process_options.radio_thread = false;  // one pass after each tick: step()
  robot::SimRunOptions run = options_.run;
  if (options_.link == SimStationLinkKind::lora) {
    // The robot first: the station takes its base module.
    run.radio = true;
    run.scripted_person = false;
    run.radio_map = robot::lora_map_report();  // what `rb5 robot` sends over the RN2903
    run_ = std::make_unique<robot::SimRobotRun>(world, core, run, log);
    config.radio = StationRadio::rn2903;
    config.lora = run_->radio_lora();
    process_options.base_radio = run_->base_radio();
    process_ =
        std::make_unique<StationProcess>(config, options_.users, options_.paths, process_options);
  } else {
    // The station first: the robot sends to its UDP port.
    config.radio = StationRadio::udp;
    config.robots.back().udp_bind = "127.0.0.1:0";
    process_ =
        std::make_unique<StationProcess>(config, options_.users, options_.paths, process_options);
    robot::SimStationLink link;
    link.udp = {"127.0.0.1", 0, "127.0.0.1", process_->udp_port(0)};
    link.key = key;
    link.station_on_sim_clock = true;
    link.map = robot::wifi_map_report();
    run.station = link;
    run_ = std::make_unique<robot::SimRobotRun>(world, core, run, log);
  }
  clock_ = &run_->clock();
  process_->start();
}

SimStationRun::~SimStationRun() {
  shutdown();
}

double SimStationRun::now_s() const {
  // Before the robot exists (the UDP order) the ManualClock's start, 1000 s, as it will read.
  const ManualClock* clock = clock_.load();
  return clock ? std::chrono::duration<double>(clock->now().time_since_epoch()).count() : 1000.0;
}

bool SimStationRun::step() {
  if (!run_->step()) return false;
  process_->step_radio();
  return true;
}

void SimStationRun::shutdown() {
  if (run_) run_->shutdown();
  if (process_) process_->stop();
}

}  // namespace rb5::station
