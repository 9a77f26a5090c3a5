// Placeholder until the demo command's issue lands.
#include <stdexcept>

#include "cli/commands.hpp"

namespace rb5::cli {

void add_demo_command(CLI::App& app) {
  app.add_subcommand("demo", "(not built yet)")->callback([] {
    throw std::runtime_error("the demo command is not built yet");
  });
}

}  // namespace rb5::cli
