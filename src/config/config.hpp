// The aggregate configuration of the exploration core, with the SPEC's defaults, loadable from
// YAML. Every key is optional; an unknown key or an out-of-range value is an error naming the key
// path (e.g. `planning.safety_margin_m`) and the file. The keys are documented in docs/core.md.
#pragma once

#include <stdexcept>
#include <string>

#include "common/robot_config.hpp"
#include "control/control_config.hpp"
#include "explorer/explorer_config.hpp"
#include "global/global_config.hpp"
#include "perception/perception_config.hpp"
#include "planning/planning_config.hpp"

namespace rb5 {

struct Config {
  RobotConfig robot;
  CameraConfig camera;
  PerceptionConfig perception;
  PlanningConfig planning;
  ControlConfig control;
  ExplorerConfig explorer;
  GlobalConfig global;  ///< the global layer (docs/core.md, "The global layer")
};

/// A configuration error: `key()` is the key path ("planning.safety_margin_m"), what() is the full
/// message including the source (file name or "<string>").
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(const std::string& source, const std::string& key, const std::string& problem);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// Loads YAML over the defaults. Throws ConfigError (missing file, syntax, unknown key, wrong type,
/// out-of-range value).
Config load_config_yaml(const std::string& path);
Config load_config_yaml_string(const std::string& yaml, const std::string& source = "<string>");

/// Checks every value; throws ConfigError naming the first bad key path.
void validate(const Config& config, const std::string& source = "<config>");

/// The configuration as YAML (every key, the current values): `rb5 demo --print-config`.
std::string to_yaml(const Config& config);

}  // namespace rb5
