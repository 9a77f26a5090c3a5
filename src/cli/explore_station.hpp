// `rb5 explore --station [ADDR]:PORT`: the simulated exploration in real time with the base
// station's page attached through the emulated RN2903 pair (station/sim_station_run.hpp): a
// person watches the robot explore in the browser and takes over when it asks for help.
#pragma once

#include <cstdint>
#include <string>

#include "config/config.hpp"
#include "sim/world.hpp"

namespace rb5::cli {

struct ExploreStationArgs {
  std::string listen;      ///< [ADDR]:PORT for the page; no address: localhost
  std::string users_file;  ///< `rb5 station adduser`'s file; "": a one-off user for this run
  std::uint64_t seed = 1;
  double max_time_s = 1200.0;  ///< simulated = wall seconds
  std::string out_dir;         ///< prepared; events.jsonl, metrics.json, trajectory.csv go there
  bool quiet = false;
};

/// Runs until the time limit, the explorer is done, or SIGINT/SIGTERM. Returns the exit code.
int run_explore_station(const sim::World& world, const Config& core, const ExploreStationArgs& a);

}  // namespace rb5::cli
