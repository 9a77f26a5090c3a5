// The frontier search behind the explorer's Travelling state: from the robot's cell over the
// seen free cells of the explored grid P to the nearest reachable frontier, and the grid path
// there. A seam: the global layer may replace it by any function with the same inputs/outputs.
//
// Dijkstra over free cells with the planning clearance (robot half width +
// planning.safety_margin_m; a first pass keeps explorer.path_comfort_margin_m more), each step
// weighted by a penalty that grows as the clearance falls under `path_wall_distance_m`, so paths
// run down the middle of corridors. A target is a frontier cell the robot's body fits at (half
// width + body_clearance_margin_m), at least `frontier_min_cells` frontier cells in its 5 x 5
// window, not opening only onto an enclosed unknown pocket under `frontier_min_unknown_m2`
// (unknown_pocket.hpp), `frontier_min_distance_m` from the robot and not within
// `blacklist_radius_m` of a given-up target. With none reachable: the nearest frontier cluster at
// least `help_frontier_min_m` long, not within `blacklist_radius_m` of one not to ask for (asked or
// tried already), that the body reaches (else the nearest such in a straight line), and
// the reachable cell nearest to it where the robot's front stands short of control.stop_distance_m
// from obstacles and the camera sees the frontier (frontier_view_min_m away: the approach cell).
// The explorer keys are documented in explorer_config.hpp.
#pragma once

#include <cstddef>
#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"
#include "explorer/unknown_pocket.hpp"

namespace rb5 {

struct Config;

/// What one search found.
struct FrontierTarget {
  bool found = false;  ///< a reachable frontier: target_map and path_map are set
  /// A frontier is left: one the planner's clearance reaches, or (to ask for help) a cluster at
  /// least help_frontier_min_m long; false = nothing left: done.
  bool real_frontier = false;
  Vec2 target_map = Vec2::Zero();
  std::size_t reachable_frontier_cells = 0;
  /// No reachable frontier but a real one exists: the reachable cell nearest to it (the robot
  /// goes there before asking for help, e.g. right at a too-narrow tunnel entrance).
  bool approach_found = false;
  Vec2 approach_map = Vec2::Zero();
  Vec2 frontier_map = Vec2::Zero();  ///< the frontier help is needed for (real_frontier, !found)
  /// Waypoints every ~path_waypoint_spacing_m from the robot to the target (or approach cell).
  std::vector<Vec2> path_map;
};

/// Reused working memory of the search (bounding box of the touched cells).
struct FrontierSearchBuffers {
  std::vector<float> clearance;
  std::vector<float> clearance_stamp;  ///< one occupied cell's clearance per offset
  std::vector<int> parent;
  std::vector<float> cost;
  std::vector<int> settled;
  std::vector<int> reached;
  std::vector<int> cluster;
  UnknownPocketBuffers pocket;
  std::vector<Vec2> skip_targets, skip_help;  ///< choose_frontier's lists
};

/// What the Explorer remembers of its frontiers with the global layer off (map frame).
struct FrontierMemory {
  std::vector<Vec2> given_up;  ///< targets whose trip failed, or that stayed unseen when faced
  /// Stayed unseen with the robot facing them from at least frontier_view_min_m: really tried.
  std::vector<Vec2> looked;
  std::vector<Vec2> retried;  ///< given up, then set out for once more (not again)
  /// Targets of trips that never moved the robot: skipped as targets while it stays there.
  std::vector<Vec2> held;
  std::vector<Vec2> asked;  ///< frontiers a person was asked for (not asked for again)
};

/// The search with the robot, planning, control and explorer keys of `config` (the ones named
/// above). `blacklist_map`: targets given up (none within blacklist_radius_m is chosen).
FrontierTarget find_frontier(const ExploredGrid& grid, const Pose2& pose_map, const Config& config,
                             const std::vector<Vec2>& blacklist_map,
                             FrontierSearchBuffers& buffers);
FrontierTarget find_frontier(const ExploredGrid& grid, const Pose2& pose_map, const Config& config,
                             const std::vector<Vec2>& blacklist_map = {});
/// `asked_map`: frontiers not to ask a person for (asked already, or tried already: the robot
/// got there itself and it stayed unseen); none within blacklist_radius_m is asked for (with
/// only those left and no target, exploration is done). The shorter forms ask for any.
FrontierTarget find_frontier(const ExploredGrid& grid, const Pose2& pose_map, const Config& config,
                             const std::vector<Vec2>& blacklist_map,
                             const std::vector<Vec2>& asked_map, FrontierSearchBuffers& buffers);

/// The nearest distance from the robot's centre at which a frontier can be looked at: its window
/// ahead of the camera and inside its horizontal field of view [m].
double frontier_view_min_m(const Config& config);

/// The Explorer's choice with the global layer off: the nearest reachable frontier neither given
/// up nor held, else help for one neither given up nor asked for (find_frontier). With neither,
/// a given-up target not yet looked at nor retried is set out for again (`retry` true; the
/// caller adds it to `retried`). Done (`real_frontier` false) only when no such target is left:
/// every frontier the robot reaches was looked at or failed twice, and none is left to ask for.
FrontierTarget choose_frontier(const ExploredGrid& grid, const Pose2& pose_map,
                               const Config& config, const FrontierMemory& memory,
                               FrontierSearchBuffers& buffers, bool& retry);

}  // namespace rb5
