#include "cli/explore_station.hpp"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "station/password_hash.hpp"
#include "station/sim_station_run.hpp"
#include "station/station_config.hpp"

namespace rb5::cli {
namespace {

volatile std::sig_atomic_t g_explore_stop = 0;
extern "C" void on_explore_stop(int signal) {
  g_explore_stop = signal;
}

/// "[ADDR]:PORT" checked as station.yaml's `listen`; no address is localhost, never all
/// interfaces by default.
std::string listen_address(const std::string& text) {
  station::check_host_port(text, "rb5 explore", "--station");
  return text.front() == ':' ? "127.0.0.1" + text : text;
}

void print_status(station::SimStationRun& sim) {
  robot::SimRobotRun& run = sim.robot();
  const robot::ExplorerStatus status = run.runtime().explorer_status();
  std::fprintf(stderr, "\r[%7.1f s] driver %-8s explorer %-10s coverage %5.1f %% (truth)   ",
               run.time_s(), robot::to_string(run.runtime().driver()), to_string(status.state),
               100.0 * run.world().coverage());
  std::fflush(stderr);
}

}  // namespace

int run_explore_station(const sim::World& world, const Config& core, const ExploreStationArgs& a) {
  station::SimStationRunOptions options;
  options.listen = listen_address(a.listen);
  options.paths = {RB5_STATION_WEB_DIR, RB5_STATION_VENDOR_DIR};
  std::string password;
  if (a.users_file.empty()) {
    password = station::random_password();
    options.users = {{"operator", station::Right::drive, station::hash_password(password)}};
  } else {
    options.users = station::load_users(a.users_file);
    if (options.users.empty())
      throw std::runtime_error("rb5 explore --station-users: no users in " + a.users_file);
  }
  options.run.max_time_s = a.max_time_s;
  options.run.seed = a.seed;
  options.run.max_speed = 1.0;  // a person at the page: real time
  options.run.work_dir = a.out_dir;
  // A person, not a script, answers the help requests: the robot stands stuck until helped.
  options.run.end_when_stuck = false;
  std::ofstream events(std::filesystem::path(a.out_dir) / "events.jsonl");
  if (!events) throw std::runtime_error(a.out_dir + "/events.jsonl: cannot open for writing");
  robot::EventLog log(&events, 0);

  std::signal(SIGINT, on_explore_stop);
  std::signal(SIGTERM, on_explore_stop);
  station::SimStationRun sim(world, core, options, log);
  const std::string host = options.listen.substr(0, options.listen.rfind(':'));
  std::printf(
      "rb5 explore --station: %s over the emulated RN2903 pair (LoRa SF%d/%d kHz), real time\n",
      world.name.c_str(), sim.robot().radio_lora().spreading_factor,
      sim.robot().radio_lora().bandwidth_khz);
  std::printf("open http://%s:%u/ and log in as ", host.c_str(), sim.port());
  if (password.empty())
    std::printf("a user of %s\n", a.users_file.c_str());
  else
    std::printf("operator, password %s (this run only)\n", password.c_str());
  std::printf("the robot holds at its start: press \"hand back\" on the page to let it explore\n");
  std::fflush(stdout);
  double next_status_s = 0.0;
  while (!g_explore_stop && sim.step()) {
    if (!a.quiet && sim.robot().time_s() >= next_status_s) {
      print_status(sim);
      next_status_s = sim.robot().time_s() + 1.0;
    }
  }
  sim.shutdown();
  sim.robot().write_report(a.out_dir);
  const nlohmann::json m = sim.robot().metrics();
  std::printf("%s%s: %s after %.1f s: coverage %.1f %%, %d collisions, %d link sessions\n",
              a.quiet ? "" : "\n", world.name.c_str(),
              g_explore_stop ? "stopped" : m["end_reason"].get<std::string>().c_str(),
              sim.robot().time_s(), 100.0 * m["coverage"].get<double>(), m["collisions"].get<int>(),
              m["radio"]["robot_sessions"].get<int>());
  std::printf("wrote %s/{events.jsonl,metrics.json,trajectory.csv,coverage_stack.json}\n",
              a.out_dir.c_str());
  return 0;
}

}  // namespace rb5::cli
