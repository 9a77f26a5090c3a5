// The global layer around the paper's local method: the frontier map and the clearance map kept
// up to date from the explored grid's change log, the target choice over the travel costs from
// the robot, the grid path to the target, and the memory of what failed where. Plain data in and
// out: the explorer feeds it its grid and asks it where to go.
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"
#include "global/clearance_map.hpp"
#include "global/failure_memory.hpp"
#include "global/frontier_map.hpp"
#include "global/global_config.hpp"
#include "global/target_chooser.hpp"
#include "global/travel_cost_field.hpp"

namespace rb5 {

struct RobotBody {
  double half_width_m = 0.381;
  /// Where the robot may stand to look at a frontier it cannot reach: its front at least the
  /// stop distance short of every obstacle (half length + stop distance) [m].
  double stand_clearance_m = 0.9;
  /// The body's clearance for a frontier worth a person's help (half width + a margin, possibly
  /// negative: P shows gaps narrower than they are) [m].
  double body_clearance_m = 0.26;
  /// A help approach cell's least distance from its frontier (ChoiceRequest::view_min_m) [m].
  double view_min_m = 0.0;
};

class GlobalLayer {
 public:
  /// Throws std::invalid_argument naming the key when `config` is out of range, or when a body
  /// dimension is not finite and positive.
  GlobalLayer(const GlobalConfig& config, const RobotBody& body);

  /// Frontier and clearance upkeep from `grid`'s change log (each planning step, after the
  /// grid was marked). The caller clears the log afterwards.
  void update(const ExploredGrid& grid);
  /// Chooses the next target from the robot's position (see TargetChooser) and, for a target
  /// or a help approach, the path to it (path_map()).
  const TargetChoice& choose(const ExploredGrid& grid, const Vec2& robot_map, double time_s,
                             int help_reason);
  /// The path of the last choice: waypoints every waypoint_spacing_m from the robot's cell to
  /// the target (or the approach cell), the last one the goal itself; empty when none.
  const std::vector<Vec2>& path_map() const { return path_map_; }
  /// SLAM corrected the pose (loop closure): the remembered places and the target move with the
  /// correction; the frontier and clearance maps are rebuilt from the grid at the next update().
  void on_pose_correction(const Pose2& correction);

  FailureMemory& memory() { return memory_; }
  const FailureMemory& memory() const { return memory_; }
  TargetChooser& chooser() { return chooser_; }
  const TargetChooser& chooser() const { return chooser_; }
  FrontierMap& frontier() { return frontier_; }
  const FrontierMap& frontier() const { return frontier_; }
  const ClearanceMap& clearance() const { return clearance_; }
  const TravelCostField& travel() const { return field_; }
  const GlobalConfig& config() const { return config_; }
  const TravelCostParams& travel_params() const { return params_; }

 private:
  void thin_path();

  GlobalConfig config_;
  RobotBody body_;
  TravelCostParams params_;
  FrontierMap frontier_;
  ClearanceMap clearance_;
  TravelCostField field_;
  FailureMemory memory_;
  TargetChooser chooser_;
  std::vector<Vec2> path_map_;
};

}  // namespace rb5
