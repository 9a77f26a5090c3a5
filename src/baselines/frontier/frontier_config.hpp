// Parameters of the explore_lite baseline: explore.launch's values for explore_lite itself, and
// the defaults of move_base's navfn / costmap_2d for the planner under it.
#pragma once

#include "baselines/frontier/frontier_search.hpp"
#include "baselines/frontier/grid_path_planner.hpp"

namespace rb5::baselines {

struct FrontierConfig {
  FrontierSearchParams search;
  /// The inscribed radius is set from the robot's half width when the explorer is made.
  GridPathParams path;
  double planner_frequency_hz = 0.33;  ///< explore.launch [Hz], (0, 10]
  double progress_timeout_s = 30.0;    ///< explore.launch [s], > 0
  /// Resolution of the SLAM map explore_lite reads (gmapping's default delta) [m], [0.02, 0.2].
  double map_resolution_m = 0.05;
  /// move_base: the goal is reached within this [m], (0, 2]. (DWA's default 0.1 m is below what
  /// a 1 m skid-steer robot settles to; 0.3 m is common in its configurations.)
  double goal_tolerance_m = 0.3;
  /// ... then it turns to the goal's heading within this [rad], (0, 3.2] (DWA's default 0.05;
  /// explore_lite's goals all have heading 0 in the SLAM map frame).
  double yaw_goal_tolerance_rad = 0.1;
  /// The path tracker: waypoints are passed within this [m] and it aims at the farthest
  /// waypoint within the lookahead [m] (as rb5's own Travelling mode), both (0, 3].
  double waypoint_tolerance_m = 0.4;
  double lookahead_m = 1.0;
  /// move_base re-plans when the local planner cannot follow: the safety check has cut the
  /// command for this long [s], (0, 60].
  double blocked_replan_s = 2.0;
};

/// Throws std::invalid_argument naming the bad field.
void validate(const FrontierConfig& config);

}  // namespace rb5::baselines
