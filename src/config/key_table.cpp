// The one key table of the aggregate configuration: every key's path, field and range; the
// validation and its error text come from the range.
#include <cmath>
#include <sstream>

#include "common/depth_image_limits.hpp"
#include "config/config.hpp"

namespace rb5 {

ConfigError::ConfigError(const std::string& source, const std::string& key,
                         const std::string& problem)
    : std::invalid_argument(
          source + ": " + (key.empty() || problem.rfind(key, 0) == 0 ? "" : key + ": ") + problem),
      key_(key) {}

namespace {

constexpr double kPi = 3.1416;  // angle bounds as written in the rules

KeyRange closed(double lo, double hi) {
  return {lo, hi};
}
KeyRange open_low(double lo, double hi) {
  return {lo, hi, true};
}
KeyRange above_key(const char* key, double hi, bool open = true) {
  KeyRange r{0.0, hi, open};
  r.min_key = key;
  return r;
}
KeyRange noted(KeyRange r, const char* note) {
  r.note = note;
  return r;
}
KeyRange none() {
  KeyRange r;
  r.none = true;
  return r;
}

}  // namespace

std::string range_text(const KeyRange& r) {
  if (r.none) return "";
  std::ostringstream s;
  s << "must be in ";
  if (r.shown != nullptr) {
    s << r.shown;
  } else {
    s << (r.min_open ? '(' : '[');
    if (r.min_key != nullptr) {
      s << r.min_key;
    } else {
      s << r.min;
    }
    s << ", " << r.max << (r.max_open ? ')' : ']');
  }
  if (r.note != nullptr) s << ' ' << r.note;
  return s.str();
}

std::vector<KeyEntry> key_table(Config& c) {
  RobotConfig& r = c.robot;
  CameraConfig& k = c.camera;
  PerceptionConfig& p = c.perception;
  PlanningConfig& g = c.planning;
  ControlConfig& o = c.control;
  ExplorerConfig& e = c.explorer;
  GlobalConfig& gl = c.global;
  const double side_px = kMaxDepthImageSidePx;
  KeyRange bearing = closed(deg_to_rad(0.01), deg_to_rad(10.0));
  bearing.shown = "[0.01 deg, 10 deg]";
  bearing.note = "(in radians)";
  return {
      {"robot.length_m", &r.length_m, closed(0.05, 10)},
      {"robot.width_m", &r.width_m, closed(0.05, 10)},
      {"robot.clearance_m", &r.clearance_m, closed(0, 5)},
      {"robot.height_m", &r.height_m, above_key("robot.clearance_m", 10)},
      {"robot.max_speed_mps", &r.max_speed_mps, open_low(0, 20)},
      {"robot.max_turn_rate_radps", &r.max_turn_rate_radps, open_low(0, 20)},
      {"robot.max_accel_mps2", &r.max_accel_mps2, open_low(0, 100)},
      {"robot.max_turn_accel_radps2", &r.max_turn_accel_radps2, open_low(0, 100)},
      // The depth image limit of Perception, the depth PNG reader and the intrinsics reader,
      // checked before the simulator's camera or Perception allocate an image of this size.
      {"camera.intrinsics.width_px", &k.intrinsics.width_px, closed(1, side_px)},
      {"camera.intrinsics.height_px", &k.intrinsics.height_px, closed(1, side_px)},
      {"camera.intrinsics.fx_px", &k.intrinsics.fx_px, open_low(0, 1e5)},
      {"camera.intrinsics.fy_px", &k.intrinsics.fy_px, open_low(0, 1e5)},
      {"camera.intrinsics.cx_px", &k.intrinsics.cx_px, closed(-1e5, 1e5)},
      {"camera.intrinsics.cy_px", &k.intrinsics.cy_px, closed(-1e5, 1e5)},
      {"camera.extrinsics.x_m", &k.extrinsics.x_m, closed(-10, 10)},
      {"camera.extrinsics.y_m", &k.extrinsics.y_m, closed(-10, 10)},
      {"camera.extrinsics.z_m", &k.extrinsics.z_m, closed(0, 10)},
      {"camera.extrinsics.pitch_down_rad", &k.extrinsics.pitch_down_rad, closed(-1.5, 1.5)},
      {"camera.extrinsics.yaw_rad", &k.extrinsics.yaw_rad, closed(-kPi, kPi)},
      {"camera.hfov_rad", &k.hfov_rad, closed(0.01, 3.1)},
      {"camera.vfov_rad", &k.vfov_rad, closed(0.01, 3.1)},
      {"camera.min_range_m", &k.min_range_m, closed(0, 100)},
      {"camera.max_range_m", &k.max_range_m, above_key("camera.min_range_m", 1000)},
      {"camera.depth_scale_m", &k.depth_scale_m, open_low(0, 1)},
      {"perception.range_limit_m", &p.range_limit_m, open_low(0, 100)},
      {"perception.height_margin_m", &p.height_margin_m, closed(0, 10)},
      {"perception.cluster_epsilon_m", &p.cluster_epsilon_m, open_low(0, 10)},
      {"perception.bearing_resolution_rad", &p.bearing_resolution_rad, bearing},
      {"perception.corridor_margin_m", &p.corridor_margin_m, closed(0, 10)},
      {"perception.negative_obstacle_depth_m", &p.negative_obstacle_depth_m, open_low(0, 10)},
      {"perception.negative_obstacle_min_points", &p.negative_obstacle_min_points,
       closed(1, 1000000)},
      {"planning.safety_margin_m", &g.safety_margin_m, closed(0, 5)},
      {"planning.candidate_count", &g.candidate_count, closed(3, 1001)},
      {"planning.gap_candidates", &g.gap_candidates, none()},
      {"planning.min_end_range_m", &g.min_end_range_m, closed(0, 100)},
      {"planning.max_end_range_m", &g.max_end_range_m,
       above_key("planning.min_end_range_m", 100, false)},
      {"planning.end_range_attempts", &g.end_range_attempts, closed(1, 20)},
      {"planning.end_range_step_m", &g.end_range_step_m, closed(0.05, 10)},
      {"planning.end_slope_ratio", &g.end_slope_ratio, closed(-2, 2)},
      {"planning.sample_step_m", &g.sample_step_m, closed(0.005, 1)},
      {"planning.near_field_m", &g.near_field_m, closed(0, 10)},
      {"planning.full_view_check_m", &g.full_view_check_m, above_key("planning.near_field_m", 100)},
      {"planning.max_curvature_per_m", &g.max_curvature_per_m, open_low(0, 100)},
      {"planning.straight_tolerance_m", &g.straight_tolerance_m, closed(0, 1)},
      {"control.k_e_straight", &o.k_e_straight, open_low(0, 100)},
      {"control.k_e_normal", &o.k_e_normal, open_low(0, 100)},
      {"control.k_e_sharp", &o.k_e_sharp, open_low(0, 100)},
      {"control.curvature_straight_per_m", &o.curvature_straight_per_m, closed(0, 100)},
      {"control.curvature_sharp_per_m", &o.curvature_sharp_per_m,
       above_key("control.curvature_straight_per_m", 100, false)},
      {"control.heading_gain_per_s", &o.heading_gain_per_s, open_low(0, 100)},
      {"control.feedforward", &o.feedforward, none()},
      {"control.theta", &o.theta, open_low(0, 1e6)},
      {"control.cruise_speed_mps", &o.cruise_speed_mps, closed(0, 10)},
      {"control.heading_stop_rad", &o.heading_stop_rad, closed(0.01, kPi)},
      {"control.stop_distance_m", &o.stop_distance_m, closed(0, 10)},
      {"control.slow_distance_m", &o.slow_distance_m, above_key("control.stop_distance_m", 50)},
      {"control.track_width_m", &o.track_width_m, closed(0, 10)},
      {"control.footprint_margin_m", &o.footprint_margin_m, closed(0, 1)},
      {"control.safety_horizon_s", &o.safety_horizon_s, closed(0, 10)},
      {"explorer.grid_cell_m", &e.grid_cell_m, closed(0.01, 2)},
      {"explorer.grid_size_m", &e.grid_size_m,
       noted(closed(1, 2000), "and at most 20000 cells per side")},
      {"explorer.boundary_map", &e.boundary_map, none()},
      {"explorer.boundary_tolerance_m", &e.boundary_tolerance_m, closed(0, 10)},
      {"explorer.done_coverage_fraction", &e.done_coverage_fraction, closed(0, 1)},
      {"explorer.min_observed_fraction", &e.min_observed_fraction, closed(0, 1)},
      {"explorer.blind_frames_to_stuck", &e.blind_frames_to_stuck, closed(1, 100000)},
      {"explorer.recovery_turn_rate_radps", &e.recovery_turn_rate_radps, open_low(0, 10)},
      {"explorer.recovery_turn_rad", &e.recovery_turn_rad, closed(0, 20)},
      {"explorer.recovery_backoff_m", &e.recovery_backoff_m, closed(0, 10)},
      {"explorer.recovery_backoff_speed_mps", &e.recovery_backoff_speed_mps, open_low(0, 5)},
      {"explorer.turn_in_place_margin_m", &e.turn_in_place_margin_m, closed(0, 2)},
      {"explorer.unknown_blocks_sweep", &e.unknown_blocks_sweep, none()},
      {"explorer.clear_from_m", &e.clear_from_m, closed(0, 1000)},
      {"explorer.clear_short_m", &e.clear_short_m, closed(0, 10)},
      {"explorer.exhausted_window_s", &e.exhausted_window_s, closed(0.1, 3600)},
      {"explorer.exhausted_min_gain_m2", &e.exhausted_min_gain_m2, closed(0, 1e6)},
      {"explorer.help_after_s", &e.help_after_s, closed(1, 1e6)},
      {"explorer.frontier_min_cells", &e.frontier_min_cells,
       noted(closed(1, 25), "(counted in a 5 x 5 window)")},
      {"explorer.body_clearance_margin_m", &e.body_clearance_margin_m, closed(-0.3, 1)},
      {"explorer.help_frontier_min_m", &e.help_frontier_min_m, closed(0, 100)},
      {"explorer.frontier_min_unknown_m2", &e.frontier_min_unknown_m2, closed(0, 100)},
      {"explorer.help_memory", &e.help_memory, none()},
      {"explorer.travel_waypoint_tolerance_m", &e.travel_waypoint_tolerance_m, closed(0.01, 10)},
      {"explorer.travel_timeout_s", &e.travel_timeout_s, closed(1, 1e6)},
      {"explorer.travel_aim_distance_m", &e.travel_aim_distance_m, closed(0.1, 10)},
      {"explorer.travel_face_distance_m", &e.travel_face_distance_m, closed(0, 20)},
      {"explorer.travel_progress_m", &e.travel_progress_m, closed(0.01, 10)},
      {"explorer.travel_progress_timeout_s", &e.travel_progress_timeout_s, closed(1, 3600)},
      {"explorer.travel_safety_stop_timeout_s", &e.travel_safety_stop_timeout_s, closed(0.1, 3600)},
      {"explorer.facing_tolerance_rad", &e.facing_tolerance_rad, closed(0.01, kPi)},
      {"explorer.approach_refused_turn_s", &e.approach_refused_turn_s, closed(0, 600)},
      {"explorer.approach_arrival_m", &e.approach_arrival_m, closed(0.1, 10)},
      {"explorer.blocked_recovery_s", &e.blocked_recovery_s, closed(0.1, 600)},
      {"explorer.planner_memory_radius_m", &e.planner_memory_radius_m, closed(0, 20)},
      {"explorer.safety_memory_radius_m", &e.safety_memory_radius_m, closed(0.5, 20)},
      {"explorer.safety_memory_inflation_cells", &e.safety_memory_inflation_cells, closed(0, 3)},
      {"explorer.safety_scan_memory_m", &e.safety_scan_memory_m, closed(0, 10)},
      {"explorer.safety_room_max_m", &e.safety_room_max_m, closed(0, 2)},
      {"explorer.safety_room_speed_mps", &e.safety_room_speed_mps, closed(0.02, 1)},
      {"explorer.safety_arc_radius_m", &e.safety_arc_radius_m, closed(0, 2)},
      {"explorer.frontier_min_distance_m", &e.frontier_min_distance_m, closed(0, 20)},
      {"explorer.blacklist_radius_m", &e.blacklist_radius_m, closed(0, 20)},
      {"explorer.path_comfort_margin_m", &e.path_comfort_margin_m, closed(0, 5)},
      {"explorer.path_wall_distance_m", &e.path_wall_distance_m, closed(0.1, 10)},
      {"explorer.path_wall_penalty", &e.path_wall_penalty, closed(0, 100)},
      {"explorer.path_waypoint_spacing_m", &e.path_waypoint_spacing_m, closed(0.05, 10)},
      {"explorer.max_control_dt_s", &e.max_control_dt_s, closed(0.01, 10)},
      {"explorer.pose_jump_m", &e.pose_jump_m, closed(0.01, 100)},
      {"explorer.pose_jump_rad", &e.pose_jump_rad, closed(0.01, 6.3)},
      {"explorer.planning_period_s", &e.planning_period_s, closed(0.01, 60)},
      {"explorer.frame_age_margin_s", &e.frame_age_margin_s, closed(0.05, 10)},
      {"explorer.max_pose_age_s", &e.max_pose_age_s, closed(0.01, 10)},
      // The global layer's own keys (the fields it shares with the explorer come from there,
      // global_config_of()); validate_global_config() checks a GlobalConfig by these rows.
      {"global.enabled", &gl.enabled, none()},
      {"global.start_free_radius_m", &gl.start_free_radius_m, closed(0, 3)},
      {"global.gain_weight", &gl.gain_weight, closed(0, 100)},
      {"global.gain_cap_m", &gl.gain_cap_m, closed(0.1, 1000)},
      {"global.switch_margin_m", &gl.switch_margin_m, closed(0, 1000)},
      {"global.follow_radius_m", &gl.follow_radius_m, closed(0.1, 20)},
      {"global.give_up_failures", &gl.give_up_failures, closed(1, 100)},
      {"global.failure_penalty_m", &gl.failure_penalty_m, closed(0, 1e4)},
      {"global.help_penalty_m", &gl.help_penalty_m, closed(0, 1e4)},
      {"global.memory_half_life_s", &gl.memory_half_life_s, closed(1, 1e6)},
      {"global.help_repeat_after_s", &gl.help_repeat_after_s, closed(0, 1e6)},
      {"global.memory_capacity", &gl.memory_capacity, closed(1, 100000)},
      {"global.stuck_avoid_weight", &gl.stuck_avoid_weight, closed(0, 1000)},
      {"global.stale_view_radius_m", &gl.stale_view_radius_m, closed(0.1, 10)},
      {"global.stale_view_s", &gl.stale_view_s, closed(0.5, 600)},
  };
}

namespace {

double value_of(const KeyField& f) {
  return std::visit(
      [](auto* v) -> double {
        using T = std::remove_pointer_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::vector<Vec2>> || std::is_same_v<T, bool>) {
          return 0.0;
        } else {
          return static_cast<double>(*v);
        }
      },
      f);
}

bool in_range(double v, double lo, const KeyRange& r) {
  if (!std::isfinite(v)) return false;
  const bool above = r.min_open ? v > lo : v >= lo;
  const bool below = r.max_open ? v < r.max : v <= r.max;
  return above && below;
}

[[noreturn]] void fail(const std::string& source, const std::string& key, double value,
                       const std::string& rule) {
  std::ostringstream s;
  s << key << " = " << value << " is invalid: " << rule;
  throw ConfigError(source, key, s.str());
}

}  // namespace

namespace {

const KeyEntry& entry_of(const std::vector<KeyEntry>& table, const std::string& key) {
  for (const KeyEntry& k : table) {
    if (k.key == key) return k;
  }
  throw std::logic_error("key table: no key " + key);
}

// A key is selected by its full path, or by a prefix ending in '.' ("global.").
bool selected(const std::string& key, const std::vector<std::string>& keys) {
  for (const std::string& k : keys) {
    if (key == k || (!k.empty() && k.back() == '.' && key.rfind(k, 0) == 0)) return true;
  }
  return false;
}

void check_ranges(const std::vector<KeyEntry>& table, const std::vector<std::string>* keys,
                  const std::string& source) {
  for (const KeyEntry& k : table) {
    if (k.range.none || (keys != nullptr && !selected(k.key, *keys))) continue;
    const double v = value_of(k.field);
    const double lo =
        k.range.min_key ? value_of(entry_of(table, k.range.min_key).field) : k.range.min;
    if (!in_range(v, lo, k.range)) fail(source, k.key, v, range_text(k.range));
  }
}

}  // namespace

void validate_keys(const Config& config, const std::vector<std::string>& keys,
                   const std::string& source) {
  Config copy = config;  // the table points into a Config it may not change
  for (const std::string& k : keys) {
    if (k.empty() || k.back() == '.') continue;
    entry_of(key_table(copy), k);  // a misspelt key is a programming error, not a pass
  }
  check_ranges(key_table(copy), &keys, source);
}

void validate(const Config& config, const std::string& source) {
  Config copy = config;  // the table points into a Config it may not change
  const std::vector<KeyEntry> table = key_table(copy);
  const auto entry = [&](const char* key) -> const KeyEntry& { return entry_of(table, key); };
  check_ranges(table, nullptr, source);
  // What a range alone does not say.
  const ExplorerConfig& e = config.explorer;
  if (e.grid_size_m / e.grid_cell_m > 20000.0) {
    fail(source, "explorer.grid_size_m", e.grid_size_m,
         range_text(entry("explorer.grid_size_m").range));
  }
  if (!e.boundary_map.empty()) {
    if (e.boundary_map.size() < 3) {
      fail(source, "explorer.boundary_map", static_cast<double>(e.boundary_map.size()),
           "needs at least 3 vertices");
    }
    for (const Vec2& v : e.boundary_map) {
      if (!v.allFinite()) {
        fail(source, "explorer.boundary_map", v.x() + v.y(), "vertices must be finite");
      }
    }
  }
}

}  // namespace rb5
