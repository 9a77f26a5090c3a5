// The `rb5` program's subcommands. Each area registers its own in its own file.
#pragma once

#include <CLI/CLI.hpp>

namespace rb5::cli {

void add_demo_command(CLI::App& app);     // demo_command.cpp: the exploration core on a frame
void add_explore_command(CLI::App& app);  // explore_command.cpp: simulated exploration
void add_drive_command(CLI::App& app);    // drive_command.cpp: motor-controller bring-up
void add_radio_command(CLI::App& app);    // radio_command.cpp: LoRa tools
void add_bench_command(CLI::App& app);    // bench_command.cpp: sweeps of explore runs
void add_robot_command(CLI::App& app);    // robot_command.cpp: the robot program
void add_station_command(CLI::App& app);  // station_command.cpp: the base station

}  // namespace rb5::cli
