// Placeholder until the radio command's issue lands.
#include <stdexcept>

#include "cli/commands.hpp"

namespace rb5::cli {

void add_radio_command(CLI::App& app) {
  app.add_subcommand("radio", "(not built yet)")->callback([] {
    throw std::runtime_error("the radio command is not built yet");
  });
}

}  // namespace rb5::cli
