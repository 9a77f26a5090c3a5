// YAML loading and printing of the aggregate configuration (library rb5::config_yaml, the only
// part of the configuration that links yaml-cpp: the CLI, the robot program and the simulator
// link it, the explorer does not). Every key is optional; an unknown key, a wrong type or an
// out-of-range value is a ConfigError naming the key path and the file.
#pragma once

#include <string>

#include "config/config.hpp"

namespace rb5 {

/// Loads YAML over the defaults. Throws ConfigError (missing file, syntax, unknown key, wrong type,
/// out-of-range value).
Config load_config_yaml(const std::string& path);
Config load_config_yaml_string(const std::string& yaml, const std::string& source = "<string>");

/// The configuration as YAML (every key, the current values): `rb5 demo --print-config`.
std::string to_yaml(const Config& config);

}  // namespace rb5
