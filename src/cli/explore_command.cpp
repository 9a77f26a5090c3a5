// Placeholder until the explore command's issue lands.
#include <stdexcept>

#include "cli/commands.hpp"

namespace rb5::cli {

void add_explore_command(CLI::App& app) {
  app.add_subcommand("explore", "(not built yet)")->callback([] {
    throw std::runtime_error("the explore command is not built yet");
  });
}

}  // namespace rb5::cli
