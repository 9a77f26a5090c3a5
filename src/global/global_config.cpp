// The global layer's configuration: taken from the aggregate configuration, and checked by the
// key table's ranges (one range per key, one place).
#include "global/global_config.hpp"

#include <algorithm>

#include "config/config.hpp"

namespace rb5 {

GlobalConfig global_config_of(const Config& c) {
  const ExplorerConfig& e = c.explorer;
  GlobalConfig g = c.global;
  g.min_cluster_cells = e.frontier_min_cells;
  g.help_min_size_m = e.help_frontier_min_m;
  g.min_unknown_m2 = e.frontier_min_unknown_m2;
  g.prefer_clearance_m = e.path_wall_distance_m;
  g.centre_weight = e.path_wall_penalty;
  g.waypoint_spacing_m = e.path_waypoint_spacing_m;
  // Nearer than the face distance the travel would only turn to look: the local planner's
  // business (a turn the safety filter refuses there held the robot for good).
  g.min_target_distance_m = std::max(e.frontier_min_distance_m, e.travel_face_distance_m);
  g.path_margin_m = c.planning.safety_margin_m;
  g.memory_radius_m = e.blacklist_radius_m;
  return g;
}

void validate_global_config(const GlobalConfig& g, const std::string& source) {
  // The inverse of global_config_of(): each [explorer] field where its key would hold it.
  Config c;
  c.global = g;
  ExplorerConfig& e = c.explorer;
  e.frontier_min_cells = g.min_cluster_cells;
  e.help_frontier_min_m = g.help_min_size_m;
  e.frontier_min_unknown_m2 = g.min_unknown_m2;
  e.path_wall_distance_m = g.prefer_clearance_m;
  e.path_wall_penalty = g.centre_weight;
  e.path_waypoint_spacing_m = g.waypoint_spacing_m;
  e.frontier_min_distance_m = g.min_target_distance_m;
  c.planning.safety_margin_m = g.path_margin_m;
  e.blacklist_radius_m = g.memory_radius_m;
  validate_keys(c,
                {"global.", "explorer.frontier_min_cells", "explorer.help_frontier_min_m",
                 "explorer.frontier_min_unknown_m2", "explorer.path_wall_distance_m",
                 "explorer.path_wall_penalty", "explorer.path_waypoint_spacing_m",
                 "explorer.frontier_min_distance_m", "planning.safety_margin_m",
                 "explorer.blacklist_radius_m"},
                source);
}

}  // namespace rb5
