// The aggregate configuration of the exploration core, with the SPEC's defaults, and its one key
// table: every key's path (e.g. `planning.safety_margin_m`), field and range, from which the
// validation and its error text come. Plain structs only: YAML loading is in config_yaml.hpp
// (library rb5::config_yaml), so the explorer does not link yaml-cpp. The keys are documented in
// the README's Configuration section and docs/core.md.
#pragma once

#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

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

/// A key's allowed values: [min, max], either end open; the lower end may be another key's value
/// (`min_key`, e.g. robot.height_m above robot.clearance_m). Booleans and lists have none.
struct KeyRange {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;
  bool max_open = false;
  const char* min_key = nullptr;
  const char* note = nullptr;   ///< appended to the rule in the error text
  const char* shown = nullptr;  ///< the bounds as written in the rule, when not the numbers
  bool none = false;            ///< no range (bool, list)
};

using KeyField = std::variant<double*, int*, std::size_t*, bool*, std::vector<Vec2>*>;
struct KeyEntry {
  std::string key;  ///< path, e.g. "planning.safety_margin_m"
  KeyField field;
  KeyRange range;
};

/// The key table: every key of `config` (pointing into it) with its range.
std::vector<KeyEntry> key_table(Config& config);
/// "must be in [0.05, 10]" etc.: the rule a key's range states.
std::string range_text(const KeyRange& range);

/// Checks every value against the key table; throws ConfigError naming the first bad key path.
void validate(const Config& config, const std::string& source = "<config>");
/// The same for the keys in `keys` only (a path, or a prefix ending in '.', e.g. "global.").
void validate_keys(const Config& config, const std::vector<std::string>& keys,
                   const std::string& source);

}  // namespace rb5
