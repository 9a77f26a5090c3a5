// Parameters of the explore_lite baseline: explore.launch's values for explore_lite itself, and
// move_base's defaults (navfn, costmap_2d, base_local_planner, rotate_recovery) under it.
#pragma once

#include "baselines/frontier/frontier_search.hpp"
#include "baselines/frontier/move_base.hpp"

namespace rb5::baselines {

struct FrontierConfig {
  FrontierSearchParams search;
  MoveBaseParams move_base;
  double planner_frequency_hz = 0.33;  ///< explore.launch [Hz], (0, 10]
  double progress_timeout_s = 30.0;    ///< explore.launch [s], > 0
  /// Resolution of the SLAM map explore_lite reads (gmapping's default delta) [m], [0.02, 0.2].
  double map_resolution_m = 0.05;
  /// rb5's safety check treats never-seen cells beside the robot as obstacles for turns and
  /// backing up (explorer.unknown_blocks_sweep); move_base's local costmap (track_unknown_space
  /// false, its default) treats them as free, and so does this planner unless this is true.
  bool unknown_blocks_turns = false;
  /// Not explore_lite: the `frontier-spin` variant turns a full turn in place at the start and
  /// at each goal reached before explore_lite plans again (as users of narrow-view sensors
  /// configure). Off in `frontier`.
  bool spin_at_goal = false;
};

/// Throws std::invalid_argument naming the bad field.
void validate(const FrontierConfig& config);

}  // namespace rb5::baselines
