// rb5: the front door. `rb5 explore` runs the main job (a simulated exploration).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rb5: low-cost autonomous long-term exploration"};
  app.require_subcommand(1);
  rb5::cli::add_demo_command(app);
  rb5::cli::add_explore_command(app);
  rb5::cli::add_drive_command(app);
  rb5::cli::add_radio_command(app);
  rb5::cli::add_bench_command(app);
  rb5::cli::add_robot_command(app);
  rb5::cli::add_station_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rb5: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
