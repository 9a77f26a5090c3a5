// One place that checks every global-layer key against its range.
#include "global/global_config.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rb5 {

namespace {

template <typename T>
void require_range(const std::string& prefix, const char* key, T value, T lo, T hi) {
  if (std::isfinite(static_cast<double>(value)) && value >= lo && value <= hi) return;
  std::ostringstream s;
  s << prefix << key << " = " << value << ": must be in [" << lo << ", " << hi << "]";
  throw GlobalConfigError(prefix + key, s.str());
}

}  // namespace

void validate_global_config(const GlobalConfig& c, const std::string& p) {
  require_range(p, "min_cluster_cells", c.min_cluster_cells, 1, 1000);
  require_range(p, "path_margin_m", c.path_margin_m, -0.3, 1.0);
  require_range(p, "prefer_clearance_m", c.prefer_clearance_m, 0.0, 10.0);
  require_range(p, "centre_weight", c.centre_weight, 0.0, 100.0);
  require_range(p, "start_free_radius_m", c.start_free_radius_m, 0.0, 3.0);
  require_range(p, "waypoint_spacing_m", c.waypoint_spacing_m, 0.05, 10.0);
  require_range(p, "gain_weight", c.gain_weight, 0.0, 100.0);
  require_range(p, "gain_cap_m", c.gain_cap_m, 0.1, 1000.0);
  require_range(p, "switch_margin_m", c.switch_margin_m, 0.0, 1000.0);
  require_range(p, "follow_radius_m", c.follow_radius_m, 0.1, 20.0);
  require_range(p, "min_target_distance_m", c.min_target_distance_m, 0.0, 20.0);
  require_range(p, "help_min_size_m", c.help_min_size_m, 0.0, 100.0);
  require_range(p, "give_up_failures", c.give_up_failures, 1.0, 100.0);
  require_range(p, "failure_penalty_m", c.failure_penalty_m, 0.0, 1e4);
  require_range(p, "help_penalty_m", c.help_penalty_m, 0.0, 1e4);
  require_range(p, "memory_radius_m", c.memory_radius_m, 0.0, 50.0);
  require_range(p, "memory_half_life_s", c.memory_half_life_s, 1.0, 1e6);
  require_range(p, "help_repeat_after_s", c.help_repeat_after_s, 0.0, 1e6);
  require_range(p, "memory_capacity", c.memory_capacity, 1, 100000);
  require_range(p, "stale_view_radius_m", c.stale_view_radius_m, 0.1, 10.0);
  require_range(p, "stale_view_s", c.stale_view_s, 0.5, 600.0);
}

}  // namespace rb5
