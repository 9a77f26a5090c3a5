// Parameters of the global layer (frontier map, target choice, global path, failure memory).
// Units are next to each field; the ranges are the key table's (src/config/key_table.cpp), which
// validate_global_config() checks.
#pragma once

#include <string>

namespace rb5 {

/// In the Explorer (`global:` keys of the configuration) the fields marked [explorer] are taken
/// from the explorer's keys of the same meaning instead (named there), so that one value has one
/// key; the others are `global.<field>`.
struct GlobalConfig {
  /// The Explorer uses the global layer (frontier map, target choice, failure memory, hand-over
  /// when the view leads into seen space). Off: the nearest reachable frontier and a permanent
  /// blacklist, as before the layer (docs/core.md, "The global layer").
  bool enabled = false;

  // --- frontier map ---
  /// Frontier clusters (8-connected frontier cells) smaller than this are ignored: speckle at
  /// the foot of a wall [cells]. [explorer] explorer.frontier_min_cells.
  int min_cluster_cells = 5;

  // --- global path (Dijkstra over the explored grid's free cells) ---
  /// A cell is passable when its distance to the nearest occupied cell is at least the robot's
  /// half width plus this [m]. The explored grid marks a cell occupied when any point
  /// falls in it, so a gap it shows is up to a cell narrower than it is. [explorer]
  /// planning.safety_margin_m (the local planner's margin).
  double path_margin_m = 0.1;
  /// Paths prefer cells at least this far from walls (the middle of a corridor); nearer, each
  /// step costs up to 1 + centre_weight times its length [m, -]. [explorer]
  /// explorer.path_wall_distance_m, explorer.path_wall_penalty.
  double prefer_clearance_m = 1.0;
  double centre_weight = 4.0;
  /// Cells within this of the robot are passable whatever their clearance: the robot has to
  /// be able to leave where it stands (pose drift can put a wall cell next to it) [m].
  double start_free_radius_m = 0.6;

  /// The path handed to the tracker keeps a cell centre every this [m]. [explorer]
  /// explorer.path_waypoint_spacing_m.
  double waypoint_spacing_m = 0.5;

  // --- target choice ---
  /// Utility of a frontier cluster = gain_weight * min(size, gain_cap_m) - travel cost (the
  /// path's clearance-weighted length) - failure penalty; the highest wins [-, m].
  double gain_weight = 1.0;
  double gain_cap_m = 8.0;
  /// Hysteresis: the current target is kept unless another beats its utility by this much
  /// (a target does not flip mid-route when a slightly better one appears) [m].
  double switch_margin_m = 4.0;
  /// The current target follows its frontier: the best frontier cell within this of it stands
  /// for it at the next choice (the frontier recedes as the robot sees it) [m].
  double follow_radius_m = 2.0;
  /// A frontier nearer the robot than this is not a target: it is in view or under the robot
  /// and the local planner sees it [m]. [explorer] explorer.frontier_min_distance_m.
  double min_target_distance_m = 1.0;

  /// With no reachable frontier, a person is asked for help only for a cluster at least this
  /// long (about the robot's width: a way on the robot fits through has a frontier that long);
  /// with only smaller leftovers, exploration is done [m]. [explorer]
  /// explorer.help_frontier_min_m.
  double help_min_size_m = 0.7;

  /// A frontier cell counts (target or help) only when the unseen cells behind it are not an
  /// enclosed pocket smaller than this (unknown_pocket.hpp: a wedge at an inner corner) [m^2].
  /// [explorer] explorer.frontier_min_unknown_m2.
  double min_unknown_m2 = 0.0;

  // --- failure memory ---
  /// A target whose approach failed adds `failure_penalty_m`, a place where a person helped
  /// `help_penalty_m`, to the travel cost of frontiers within `memory_radius_m` of it; each
  /// penalty halves every `memory_half_life_s` (not a permanent blacklist) [m, m, s].
  /// [explorer] memory_radius_m: explorer.blacklist_radius_m.
  double failure_penalty_m = 30.0;
  double help_penalty_m = 60.0;
  double memory_radius_m = 1.5;
  double memory_half_life_s = 600.0;
  /// A help request for the same place (within memory_radius_m) and reason is not repeated
  /// within this time [s].
  double help_repeat_after_s = 1800.0;
  /// Where the robot could not go on and asked for help, a path step within memory_radius_m
  /// costs up to 1 + this times its length more (halving every memory_half_life_s): after the
  /// person drove it out, routes back through that spot lose to others [-].
  double stuck_avoid_weight = 20.0;
  /// A frontier whose decayed count of failed approaches (each counting 1, halving every
  /// memory_half_life_s) reaches this is not a target until the count decays: the robot went
  /// there and could not see it, several times [-].
  double give_up_failures = 2.5;
  /// Entries kept at most (the oldest is dropped) [-].
  int memory_capacity = 256;

  // --- hand-over from the local planner (used by the Explorer) ---
  /// The local planner's chosen end point heads into the unknown when a frontier cell of P lies
  /// within this of it [m].
  double stale_view_radius_m = 1.5;
  /// Exploring hands over to the global layer when the chosen end points have had no frontier
  /// near them for this long: the robot drives through space already seen (a big hall crossed
  /// again and again), however much the view's edge still adds [s].
  double stale_view_s = 4.0;
};

struct Config;

/// The global layer's configuration in the Explorer: its own keys (`global.*`), and the fields
/// marked [explorer] from the keys named there (one value, one key).
GlobalConfig global_config_of(const Config& config);

/// Checks `config` by the key table's rows (src/config/key_table.cpp): its own fields by their
/// `global.*` keys, the [explorer] fields by the ranges of the keys they come from. Throws
/// ConfigError (a std::invalid_argument; key() is the key path) naming the first bad key, e.g.
/// "GlobalConfig: global.switch_margin_m = -1 is invalid: must be in [0, 1000]".
void validate_global_config(const GlobalConfig& config, const std::string& source = "GlobalConfig");

}  // namespace rb5
