// YAML loading and validation of the aggregate configuration (yaml-cpp).
#include "config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <sstream>
#include <variant>
#include <vector>

#include "common/depth_image_limits.hpp"
#include "control/path_controller.hpp"
#include "io/file_bytes.hpp"
#include "planning/candidate_planner.hpp"

namespace rb5 {

ConfigError::ConfigError(const std::string& source, const std::string& key,
                         const std::string& problem)
    : std::invalid_argument(
          source + ": " + (key.empty() || problem.rfind(key, 0) == 0 ? "" : key + ": ") + problem),
      key_(key) {}

namespace {

using Field = std::variant<double*, int*, std::size_t*, bool*, std::vector<Vec2>*>;
struct Entry {
  std::string key;
  Field field;
};

// Every key, by its path. Field names are the struct members (snake_case with unit suffixes).
std::vector<Entry> registry(Config& c) {
  RobotConfig& r = c.robot;
  CameraConfig& k = c.camera;
  PerceptionConfig& p = c.perception;
  PlanningConfig& g = c.planning;
  ControlConfig& o = c.control;
  ExplorerConfig& e = c.explorer;
  GlobalConfig& gl = c.global;
  return {
      {"robot.length_m", &r.length_m},
      {"robot.width_m", &r.width_m},
      {"robot.clearance_m", &r.clearance_m},
      {"robot.height_m", &r.height_m},
      {"robot.max_speed_mps", &r.max_speed_mps},
      {"robot.max_turn_rate_radps", &r.max_turn_rate_radps},
      {"robot.max_accel_mps2", &r.max_accel_mps2},
      {"robot.max_turn_accel_radps2", &r.max_turn_accel_radps2},
      {"camera.intrinsics.width_px", &k.intrinsics.width_px},
      {"camera.intrinsics.height_px", &k.intrinsics.height_px},
      {"camera.intrinsics.fx_px", &k.intrinsics.fx_px},
      {"camera.intrinsics.fy_px", &k.intrinsics.fy_px},
      {"camera.intrinsics.cx_px", &k.intrinsics.cx_px},
      {"camera.intrinsics.cy_px", &k.intrinsics.cy_px},
      {"camera.extrinsics.x_m", &k.extrinsics.x_m},
      {"camera.extrinsics.y_m", &k.extrinsics.y_m},
      {"camera.extrinsics.z_m", &k.extrinsics.z_m},
      {"camera.extrinsics.pitch_down_rad", &k.extrinsics.pitch_down_rad},
      {"camera.extrinsics.yaw_rad", &k.extrinsics.yaw_rad},
      {"camera.hfov_rad", &k.hfov_rad},
      {"camera.vfov_rad", &k.vfov_rad},
      {"camera.min_range_m", &k.min_range_m},
      {"camera.max_range_m", &k.max_range_m},
      {"camera.depth_scale_m", &k.depth_scale_m},
      {"perception.range_limit_m", &p.range_limit_m},
      {"perception.height_margin_m", &p.height_margin_m},
      {"perception.cluster_epsilon_m", &p.cluster_epsilon_m},
      {"perception.bearing_resolution_rad", &p.bearing_resolution_rad},
      {"perception.corridor_margin_m", &p.corridor_margin_m},
      {"perception.negative_obstacle_depth_m", &p.negative_obstacle_depth_m},
      {"perception.negative_obstacle_min_points", &p.negative_obstacle_min_points},
      {"planning.safety_margin_m", &g.safety_margin_m},
      {"planning.candidate_count", &g.candidate_count},
      {"planning.gap_candidates", &g.gap_candidates},
      {"planning.min_end_range_m", &g.min_end_range_m},
      {"planning.max_end_range_m", &g.max_end_range_m},
      {"planning.end_range_attempts", &g.end_range_attempts},
      {"planning.end_range_step_m", &g.end_range_step_m},
      {"planning.end_slope_ratio", &g.end_slope_ratio},
      {"planning.sample_step_m", &g.sample_step_m},
      {"planning.near_field_m", &g.near_field_m},
      {"planning.full_view_check_m", &g.full_view_check_m},
      {"planning.max_curvature_per_m", &g.max_curvature_per_m},
      {"planning.straight_tolerance_m", &g.straight_tolerance_m},
      {"control.k_e_straight", &o.k_e_straight},
      {"control.k_e_normal", &o.k_e_normal},
      {"control.k_e_sharp", &o.k_e_sharp},
      {"control.curvature_straight_per_m", &o.curvature_straight_per_m},
      {"control.curvature_sharp_per_m", &o.curvature_sharp_per_m},
      {"control.heading_gain_per_s", &o.heading_gain_per_s},
      {"control.feedforward", &o.feedforward},
      {"control.theta", &o.theta},
      {"control.cruise_speed_mps", &o.cruise_speed_mps},
      {"control.heading_stop_rad", &o.heading_stop_rad},
      {"control.stop_distance_m", &o.stop_distance_m},
      {"control.slow_distance_m", &o.slow_distance_m},
      {"control.track_width_m", &o.track_width_m},
      {"control.footprint_margin_m", &o.footprint_margin_m},
      {"control.safety_horizon_s", &o.safety_horizon_s},
      {"explorer.grid_cell_m", &e.grid_cell_m},
      {"explorer.grid_size_m", &e.grid_size_m},
      {"explorer.boundary_map", &e.boundary_map},
      {"explorer.boundary_tolerance_m", &e.boundary_tolerance_m},
      {"explorer.done_coverage_fraction", &e.done_coverage_fraction},
      {"explorer.min_observed_fraction", &e.min_observed_fraction},
      {"explorer.blind_frames_to_stuck", &e.blind_frames_to_stuck},
      {"explorer.recovery_turn_rate_radps", &e.recovery_turn_rate_radps},
      {"explorer.recovery_turn_rad", &e.recovery_turn_rad},
      {"explorer.recovery_backoff_m", &e.recovery_backoff_m},
      {"explorer.recovery_backoff_speed_mps", &e.recovery_backoff_speed_mps},
      {"explorer.turn_in_place_margin_m", &e.turn_in_place_margin_m},
      {"explorer.unknown_blocks_sweep", &e.unknown_blocks_sweep},
      {"explorer.clear_from_m", &e.clear_from_m},
      {"explorer.clear_short_m", &e.clear_short_m},
      {"explorer.exhausted_window_s", &e.exhausted_window_s},
      {"explorer.exhausted_min_gain_m2", &e.exhausted_min_gain_m2},
      {"explorer.help_after_s", &e.help_after_s},
      {"explorer.frontier_min_cells", &e.frontier_min_cells},
      {"explorer.body_clearance_margin_m", &e.body_clearance_margin_m},
      {"explorer.help_frontier_min_m", &e.help_frontier_min_m},
      {"explorer.travel_waypoint_tolerance_m", &e.travel_waypoint_tolerance_m},
      {"explorer.travel_timeout_s", &e.travel_timeout_s},
      {"explorer.travel_aim_distance_m", &e.travel_aim_distance_m},
      {"explorer.travel_face_distance_m", &e.travel_face_distance_m},
      {"explorer.travel_progress_m", &e.travel_progress_m},
      {"explorer.travel_progress_timeout_s", &e.travel_progress_timeout_s},
      {"explorer.travel_safety_stop_timeout_s", &e.travel_safety_stop_timeout_s},
      {"explorer.facing_tolerance_rad", &e.facing_tolerance_rad},
      {"explorer.approach_refused_turn_s", &e.approach_refused_turn_s},
      {"explorer.approach_arrival_m", &e.approach_arrival_m},
      {"explorer.blocked_recovery_s", &e.blocked_recovery_s},
      {"explorer.planner_memory_radius_m", &e.planner_memory_radius_m},
      {"explorer.safety_memory_radius_m", &e.safety_memory_radius_m},
      {"explorer.frontier_min_distance_m", &e.frontier_min_distance_m},
      {"explorer.blacklist_radius_m", &e.blacklist_radius_m},
      {"explorer.path_comfort_margin_m", &e.path_comfort_margin_m},
      {"explorer.path_wall_distance_m", &e.path_wall_distance_m},
      {"explorer.path_wall_penalty", &e.path_wall_penalty},
      {"explorer.path_waypoint_spacing_m", &e.path_waypoint_spacing_m},
      {"explorer.max_control_dt_s", &e.max_control_dt_s},
      {"explorer.pose_jump_m", &e.pose_jump_m},
      {"explorer.pose_jump_rad", &e.pose_jump_rad},
      {"explorer.planning_period_s", &e.planning_period_s},
      {"explorer.frame_age_margin_s", &e.frame_age_margin_s},
      {"explorer.max_pose_age_s", &e.max_pose_age_s},
      // The global layer's own keys (the fields it shares with the explorer come from there).
      {"global.start_free_radius_m", &gl.start_free_radius_m},
      {"global.gain_weight", &gl.gain_weight},
      {"global.gain_cap_m", &gl.gain_cap_m},
      {"global.switch_margin_m", &gl.switch_margin_m},
      {"global.follow_radius_m", &gl.follow_radius_m},
      {"global.give_up_failures", &gl.give_up_failures},
      {"global.failure_penalty_m", &gl.failure_penalty_m},
      {"global.help_penalty_m", &gl.help_penalty_m},
      {"global.memory_half_life_s", &gl.memory_half_life_s},
      {"global.help_repeat_after_s", &gl.help_repeat_after_s},
      {"global.memory_capacity", &gl.memory_capacity},
      {"global.stale_view_radius_m", &gl.stale_view_radius_m},
      {"global.stale_view_s", &gl.stale_view_s},
  };
}

std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

void assign(const YAML::Node& node, const Entry& entry, const std::string& source) {
  const auto fail = [&](const std::string& what) {
    throw ConfigError(source, entry.key, what + line_of(node));
  };
  try {
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
            if (!node.IsSequence()) fail("expected a list of [x, y] points");
            target->clear();
            for (const YAML::Node& v : node) {
              if (!v.IsSequence() || v.size() != 2) fail("expected a list of [x, y] points");
              target->emplace_back(v[0].as<double>(), v[1].as<double>());
            }
          } else {
            if (!node.IsScalar()) fail("expected a single value");
            if constexpr (std::is_same_v<T, std::size_t>) {
              const long long v = node.as<long long>();
              if (v < 0) fail("must not be negative, got " + node.Scalar());
              *target = static_cast<std::size_t>(v);
            } else {
              *target = node.as<T>();
            }
          }
        },
        entry.field);
  } catch (const YAML::BadConversion&) {
    fail("cannot read '" + (node.IsScalar() ? node.Scalar() : std::string("<non-scalar>")) +
         "' as the expected type");
  }
}

void walk(const YAML::Node& node, const std::string& prefix, const std::vector<Entry>& entries,
          const std::string& source) {
  if (!node.IsMap()) {
    throw ConfigError(source, prefix, "expected a mapping of keys" + line_of(node));
  }
  for (const auto& kv : node) {
    const std::string key =
        prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    bool matched = false, is_section = false;
    for (const Entry& e : entries) {
      if (e.key == key) {
        assign(kv.second, e, source);
        matched = true;
        break;
      }
      if (e.key.rfind(key + ".", 0) == 0) is_section = true;
    }
    if (matched) continue;
    if (is_section) {
      if (!kv.second.IsNull()) walk(kv.second, key, entries, source);
      continue;
    }
    throw ConfigError(source, key, "unknown key" + line_of(kv.first));
  }
}

// "section.key = value is invalid: ..." from the stage validators -> ConfigError naming the key.
[[noreturn]] void rethrow(const std::invalid_argument& e, const std::string& source) {
  const std::string what = e.what();
  const auto eq = what.find(" = ");
  throw ConfigError(source, eq == std::string::npos ? "" : what.substr(0, eq), what);
}

}  // namespace

void validate(const Config& c, const std::string& source) {
  const auto require = [&](bool ok, const std::string& key, double value, const std::string& rule) {
    if (!ok) {
      std::ostringstream s;
      s << key << " = " << value << " is invalid: " << rule;
      throw ConfigError(source, key, s.str());
    }
  };
  const auto in = [](double v, double lo, double hi) {
    return std::isfinite(v) && v >= lo && v <= hi;
  };
  try {
    validate_global_config(c.global);  // its ranges sit next to its keys
  } catch (const GlobalConfigError& e) {
    throw ConfigError(source, e.key(), e.what());
  }
  const RobotConfig& r = c.robot;
  require(in(r.length_m, 0.05, 10.0), "robot.length_m", r.length_m, "must be in [0.05, 10]");
  require(in(r.width_m, 0.05, 10.0), "robot.width_m", r.width_m, "must be in [0.05, 10]");
  require(in(r.clearance_m, 0.0, 5.0), "robot.clearance_m", r.clearance_m, "must be in [0, 5]");
  require(in(r.height_m, r.clearance_m + 1e-3, 10.0), "robot.height_m", r.height_m,
          "must be in (robot.clearance_m, 10]");
  require(in(r.max_speed_mps, 1e-3, 20.0), "robot.max_speed_mps", r.max_speed_mps,
          "must be in (0, 20]");
  require(in(r.max_turn_rate_radps, 1e-3, 20.0), "robot.max_turn_rate_radps", r.max_turn_rate_radps,
          "must be in (0, 20]");
  require(in(r.max_accel_mps2, 1e-3, 100.0), "robot.max_accel_mps2", r.max_accel_mps2,
          "must be in (0, 100]");
  require(in(r.max_turn_accel_radps2, 1e-3, 100.0), "robot.max_turn_accel_radps2",
          r.max_turn_accel_radps2, "must be in (0, 100]");
  const CameraConfig& k = c.camera;
  // The depth image limit of Perception, the depth PNG reader and the intrinsics reader, checked
  // here before the simulator's camera or Perception allocate an image of this size.
  require(k.intrinsics.width_px >= 1 && k.intrinsics.width_px <= kMaxDepthImageSidePx,
          "camera.intrinsics.width_px", k.intrinsics.width_px, "must be in [1, 4096]");
  require(k.intrinsics.height_px >= 1 && k.intrinsics.height_px <= kMaxDepthImageSidePx,
          "camera.intrinsics.height_px", k.intrinsics.height_px, "must be in [1, 4096]");
  require(in(k.intrinsics.fx_px, 1e-3, 1e5), "camera.intrinsics.fx_px", k.intrinsics.fx_px,
          "must be in (0, 1e5]");
  require(in(k.intrinsics.fy_px, 1e-3, 1e5), "camera.intrinsics.fy_px", k.intrinsics.fy_px,
          "must be in (0, 1e5]");
  require(in(k.intrinsics.cx_px, -1e5, 1e5), "camera.intrinsics.cx_px", k.intrinsics.cx_px,
          "must be finite");
  require(in(k.intrinsics.cy_px, -1e5, 1e5), "camera.intrinsics.cy_px", k.intrinsics.cy_px,
          "must be finite");
  require(in(k.extrinsics.x_m, -10, 10), "camera.extrinsics.x_m", k.extrinsics.x_m,
          "must be in [-10, 10]");
  require(in(k.extrinsics.y_m, -10, 10), "camera.extrinsics.y_m", k.extrinsics.y_m,
          "must be in [-10, 10]");
  require(in(k.extrinsics.z_m, 0.0, 10), "camera.extrinsics.z_m", k.extrinsics.z_m,
          "must be in [0, 10]");
  require(in(k.extrinsics.pitch_down_rad, -1.5, 1.5), "camera.extrinsics.pitch_down_rad",
          k.extrinsics.pitch_down_rad, "must be in [-1.5, 1.5]");
  require(in(k.extrinsics.yaw_rad, -3.1416, 3.1416), "camera.extrinsics.yaw_rad",
          k.extrinsics.yaw_rad, "must be in [-pi, pi]");
  require(in(k.hfov_rad, 0.01, 3.1), "camera.hfov_rad", k.hfov_rad, "must be in [0.01, 3.1]");
  require(in(k.vfov_rad, 0.01, 3.1), "camera.vfov_rad", k.vfov_rad, "must be in [0.01, 3.1]");
  require(in(k.min_range_m, 0.0, 100), "camera.min_range_m", k.min_range_m, "must be in [0, 100]");
  require(in(k.max_range_m, k.min_range_m + 1e-3, 1000), "camera.max_range_m", k.max_range_m,
          "must be in (camera.min_range_m, 1000]");
  require(in(k.depth_scale_m, 1e-9, 1.0), "camera.depth_scale_m", k.depth_scale_m,
          "must be in (0, 1]");
  const ExplorerConfig& e = c.explorer;
  require(in(e.grid_cell_m, 0.01, 2.0), "explorer.grid_cell_m", e.grid_cell_m,
          "must be in [0.01, 2]");
  require(in(e.grid_size_m, 1.0, 2000.0) && e.grid_size_m / e.grid_cell_m <= 20000.0,
          "explorer.grid_size_m", e.grid_size_m,
          "must be in [1, 2000] and at most 20000 cells per side");
  if (!e.boundary_map.empty()) {
    require(e.boundary_map.size() >= 3, "explorer.boundary_map",
            static_cast<double>(e.boundary_map.size()), "needs at least 3 vertices");
    for (const Vec2& v : e.boundary_map) {
      require(v.allFinite(), "explorer.boundary_map", v.x() + v.y(), "vertices must be finite");
    }
  }
  require(in(e.boundary_tolerance_m, 0.0, 10.0), "explorer.boundary_tolerance_m",
          e.boundary_tolerance_m, "must be in [0, 10]");
  require(in(e.done_coverage_fraction, 0.0, 1.0), "explorer.done_coverage_fraction",
          e.done_coverage_fraction, "must be in [0, 1]");
  require(in(e.min_observed_fraction, 0.0, 1.0), "explorer.min_observed_fraction",
          e.min_observed_fraction, "must be in [0, 1]");
  require(e.blind_frames_to_stuck >= 1 && e.blind_frames_to_stuck <= 100000,
          "explorer.blind_frames_to_stuck", e.blind_frames_to_stuck, "must be in [1, 100000]");
  require(in(e.recovery_turn_rate_radps, 1e-3, 10), "explorer.recovery_turn_rate_radps",
          e.recovery_turn_rate_radps, "must be in (0, 10]");
  require(in(e.recovery_turn_rad, 0.0, 20), "explorer.recovery_turn_rad", e.recovery_turn_rad,
          "must be in [0, 20]");
  require(in(e.recovery_backoff_m, 0.0, 10), "explorer.recovery_backoff_m", e.recovery_backoff_m,
          "must be in [0, 10]");
  require(in(e.recovery_backoff_speed_mps, 1e-3, 5), "explorer.recovery_backoff_speed_mps",
          e.recovery_backoff_speed_mps, "must be in (0, 5]");
  require(in(e.turn_in_place_margin_m, 0.0, 2.0), "explorer.turn_in_place_margin_m",
          e.turn_in_place_margin_m, "must be in [0, 2]");
  require(in(e.clear_from_m, 0.0, 1000.0), "explorer.clear_from_m", e.clear_from_m,
          "must be in [0, 1000]");
  require(in(e.clear_short_m, 0.0, 10.0), "explorer.clear_short_m", e.clear_short_m,
          "must be in [0, 10]");
  require(in(e.exhausted_window_s, 0.1, 3600), "explorer.exhausted_window_s", e.exhausted_window_s,
          "must be in [0.1, 3600]");
  require(in(e.exhausted_min_gain_m2, 0.0, 1e6), "explorer.exhausted_min_gain_m2",
          e.exhausted_min_gain_m2, "must be in [0, 1e6]");
  require(in(e.help_after_s, 1.0, 1e6), "explorer.help_after_s", e.help_after_s,
          "must be in [1, 1e6]");
  require(in(e.body_clearance_margin_m, -0.3, 1.0), "explorer.body_clearance_margin_m",
          e.body_clearance_margin_m, "must be in [-0.3, 1]");
  require(in(e.help_frontier_min_m, 0.0, 100.0), "explorer.help_frontier_min_m",
          e.help_frontier_min_m, "must be in [0, 100]");
  require(e.frontier_min_cells >= 1 && e.frontier_min_cells <= 25, "explorer.frontier_min_cells",
          e.frontier_min_cells, "must be in [1, 25] (counted in a 5 x 5 window)");
  require(in(e.travel_waypoint_tolerance_m, 0.01, 10), "explorer.travel_waypoint_tolerance_m",
          e.travel_waypoint_tolerance_m, "must be in [0.01, 10]");
  require(in(e.travel_timeout_s, 1.0, 1e6), "explorer.travel_timeout_s", e.travel_timeout_s,
          "must be in [1, 1e6]");
  require(in(e.travel_aim_distance_m, 0.1, 10.0), "explorer.travel_aim_distance_m",
          e.travel_aim_distance_m, "must be in [0.1, 10]");
  require(in(e.travel_face_distance_m, 0.0, 20.0), "explorer.travel_face_distance_m",
          e.travel_face_distance_m, "must be in [0, 20]");
  require(in(e.travel_progress_m, 0.01, 10.0), "explorer.travel_progress_m", e.travel_progress_m,
          "must be in [0.01, 10]");
  require(in(e.travel_progress_timeout_s, 1.0, 3600.0), "explorer.travel_progress_timeout_s",
          e.travel_progress_timeout_s, "must be in [1, 3600]");
  require(in(e.travel_safety_stop_timeout_s, 0.1, 3600.0), "explorer.travel_safety_stop_timeout_s",
          e.travel_safety_stop_timeout_s, "must be in [0.1, 3600]");
  require(in(e.facing_tolerance_rad, 0.01, 3.1416), "explorer.facing_tolerance_rad",
          e.facing_tolerance_rad, "must be in [0.01, 3.1416]");
  require(in(e.approach_refused_turn_s, 0.0, 600.0), "explorer.approach_refused_turn_s",
          e.approach_refused_turn_s, "must be in [0, 600]");
  require(in(e.approach_arrival_m, 0.1, 10.0), "explorer.approach_arrival_m", e.approach_arrival_m,
          "must be in [0.1, 10]");
  require(in(e.blocked_recovery_s, 0.1, 600.0), "explorer.blocked_recovery_s", e.blocked_recovery_s,
          "must be in [0.1, 600]");
  require(in(e.planner_memory_radius_m, 0.0, 20.0), "explorer.planner_memory_radius_m",
          e.planner_memory_radius_m, "must be in [0, 20]");
  require(in(e.safety_memory_radius_m, 0.5, 20.0), "explorer.safety_memory_radius_m",
          e.safety_memory_radius_m, "must be in [0.5, 20]");
  require(in(e.frontier_min_distance_m, 0.0, 20.0), "explorer.frontier_min_distance_m",
          e.frontier_min_distance_m, "must be in [0, 20]");
  require(in(e.blacklist_radius_m, 0.0, 20.0), "explorer.blacklist_radius_m", e.blacklist_radius_m,
          "must be in [0, 20]");
  require(in(e.path_comfort_margin_m, 0.0, 5.0), "explorer.path_comfort_margin_m",
          e.path_comfort_margin_m, "must be in [0, 5]");
  require(in(e.path_wall_distance_m, 0.1, 10.0), "explorer.path_wall_distance_m",
          e.path_wall_distance_m, "must be in [0.1, 10]");
  require(in(e.path_wall_penalty, 0.0, 100.0), "explorer.path_wall_penalty", e.path_wall_penalty,
          "must be in [0, 100]");
  require(in(e.path_waypoint_spacing_m, 0.05, 10.0), "explorer.path_waypoint_spacing_m",
          e.path_waypoint_spacing_m, "must be in [0.05, 10]");
  require(in(e.max_control_dt_s, 0.01, 10.0), "explorer.max_control_dt_s", e.max_control_dt_s,
          "must be in [0.01, 10]");
  require(in(e.pose_jump_m, 0.01, 100), "explorer.pose_jump_m", e.pose_jump_m,
          "must be in [0.01, 100]");
  require(in(e.pose_jump_rad, 0.01, 6.3), "explorer.pose_jump_rad", e.pose_jump_rad,
          "must be in [0.01, 6.3]");
  require(in(e.planning_period_s, 0.01, 60), "explorer.planning_period_s", e.planning_period_s,
          "must be in [0.01, 60]");
  require(in(e.frame_age_margin_s, 0.05, 10), "explorer.frame_age_margin_s", e.frame_age_margin_s,
          "must be in [0.05, 10]");
  require(in(e.max_pose_age_s, 0.01, 10), "explorer.max_pose_age_s", e.max_pose_age_s,
          "must be in [0.01, 10]");
  try {
    c.perception.validate();
    validate(c.planning);
    validate(c.control);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& err) {
    rethrow(err, source);
  }
}

Config load_config_yaml_string(const std::string& yaml, const std::string& source) {
  Config config;
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", std::string("YAML syntax error: ") + e.what());
  }
  if (!root.IsNull()) walk(root, "", registry(config), source);
  validate(config, source);
  return config;
}

Config load_config_yaml(const std::string& path) {
  std::string text;
  try {
    text = io::read_file_text(path);  // regular files only: a FIFO would hang the reader
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    throw ConfigError(path, "",
                      what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what);
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", std::string("YAML syntax error: ") + e.what());
  }
  Config config;
  if (!root.IsNull()) walk(root, "", registry(config), path);
  validate(config, path);
  return config;
}

std::string to_yaml(const Config& config) {
  Config copy = config;
  YAML::Node root;
  for (const Entry& e : registry(copy)) {
    std::vector<std::string> parts;
    std::stringstream ss(e.key);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    // Keys are two or three levels deep; yaml-cpp attaches new children only through
    // chained subscripts on the root.
    const auto put = [&](const YAML::Node& value) {
      if (parts.size() == 2) {
        root[parts[0]][parts[1]] = value;
      } else {
        root[parts[0]][parts[1]][parts[2]] = value;
      }
    };
    std::visit(
        [&](auto* v) {
          using T = std::remove_pointer_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
            YAML::Node list(YAML::NodeType::Sequence);
            for (const Vec2& p : *v) {
              YAML::Node xy(YAML::NodeType::Sequence);
              xy.push_back(p.x());
              xy.push_back(p.y());
              xy.SetStyle(YAML::EmitterStyle::Flow);
              list.push_back(xy);
            }
            put(list);
          } else if constexpr (std::is_same_v<T, double>) {
            // The shortest text that reads back exactly: 0.991, not 0.99099999999999999.
            char text[32];
            const auto end = std::to_chars(text, text + sizeof(text), *v).ptr;
            put(YAML::Node(std::string(text, end)));
          } else {
            put(YAML::Node(*v));
          }
        },
        e.field);
  }
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << root;
  return out.c_str();
}

}  // namespace rb5
