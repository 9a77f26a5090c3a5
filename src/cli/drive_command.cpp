// Placeholder until the drive command's issue lands.
#include <stdexcept>

#include "cli/commands.hpp"

namespace rb5::cli {

void add_drive_command(CLI::App& app) {
  app.add_subcommand("drive", "(not built yet)")->callback([] {
    throw std::runtime_error("the drive command is not built yet");
  });
}

}  // namespace rb5::cli
