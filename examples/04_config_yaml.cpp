// Example 4: the configuration: defaults, YAML overrides, and a clear error naming the key.
#include <cstdio>

#include "config/config.hpp"
#include "config/config_yaml.hpp"

int main() {
  const rb5::Config config = rb5::load_config_yaml_string(R"(
planning:
  safety_margin_m: 0.15
control:
  cruise_speed_mps: 0.3
)");
  std::printf("safety margin %.2f m, cruise %.2f m/s, width %.3f m (default)\n",
              config.planning.safety_margin_m, config.control.cruise_speed_mps,
              config.robot.width_m);
  try {
    rb5::load_config_yaml_string("planning:\n  safety_margin_m: -1\n", "my.yaml");
  } catch (const rb5::ConfigError& e) {
    std::printf("error in %s: %s\n", e.key().c_str(), e.what());
  }
  return 0;
}
