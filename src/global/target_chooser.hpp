// The choice of the next frontier: information (the cluster's size, capped) against the travel
// to it along the grid path (TravelCostField, not the straight line), minus the decayed penalty
// of what failed near it (FailureMemory); with hysteresis, so the target does not flip mid-route
// when a slightly better one appears (explore_lite's goal switching). The search stops as soon as
// no farther frontier can beat the best found.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"
#include "explorer/unknown_pocket.hpp"
#include "global/failure_memory.hpp"
#include "global/frontier_map.hpp"
#include "global/global_config.hpp"
#include "global/travel_cost_field.hpp"

namespace rb5 {

enum class ChoiceKind {
  kTarget,      ///< a reachable frontier: go there
  kHelpNeeded,  ///< frontiers are left but none is reachable: a person is needed
  /// Only frontiers that were given up (failure memory) are reachable, and help for them was
  /// already asked or they are too small to ask for: not done; go again (the memory decays).
  kRetry,
  kNothingLeft,  ///< no frontier reachable (fresh or given up) nor worth asking for: done
};
const char* to_string(ChoiceKind kind);

struct TargetChoice {
  ChoiceKind kind = ChoiceKind::kNothingLeft;
  Vec2 target_map =
      Vec2::Zero();  ///< kTarget, kRetry: the frontier cell; kHelpNeeded: the frontier
  GridIndex target_cell;
  double utility = 0.0;  ///< of the target (kTarget)
  double travel_cost_m = 0.0;
  double cluster_size_m = 0.0;
  bool kept_current = false;  ///< hysteresis kept the previous target (or its frontier's)
  /// kHelpNeeded: the reached cell nearest the frontier where the robot can stand (clearance
  /// at least the request's stand_clearance_m), to go to before asking.
  bool has_approach = false;
  Vec2 approach_map = Vec2::Zero();
  GridIndex approach_cell;
  /// kRetry: when the decayed failure count near the target falls under give_up_failures (it is
  /// then a target again by itself) [s, the request's clock].
  double retry_at_s = 0.0;
  std::size_t clusters = 0;       ///< clusters considered
  std::size_t settled_cells = 0;  ///< cells the travel search settled (work done)
};

struct ChoiceRequest {
  Vec2 robot_map = Vec2::Zero();
  double time_s = 0.0;
  /// Where the robot may stand to look at a frontier it cannot reach [m of clearance].
  double stand_clearance_m = 0.9;
  /// A frontier cell counts for help only where the robot's body could be (this clearance,
  /// under the path's: P shows gaps narrower than they are) [m].
  double body_clearance_m = 0.26;
  /// The approach cell is at least this far from the frontier (nearer, it lies beside or behind
  /// the camera and a look says nothing) [m].
  double view_min_m = 0.0;
  /// The reason code a help request for an unreachable frontier is remembered under.
  int help_reason = 0;
};

class TargetChooser {
 public:
  explicit TargetChooser(const GlobalConfig& config);

  /// Chooses among `frontier`'s clusters with the travel search `field` already begun at the
  /// robot (it is run as far as needed; for kHelpNeeded to the end). Remembers a kTarget as
  /// the current target for the hysteresis.
  const TargetChoice& choose(FrontierMap& frontier, TravelCostField& field,
                             const ClearanceMap& clearance, const ExploredGrid& grid,
                             const FailureMemory& memory, const ChoiceRequest& request);

  bool has_target() const { return has_target_; }
  const Vec2& target_map() const { return target_map_; }
  /// Forget the current target (arrived, given up, a person took over).
  void clear_target() { has_target_ = false; }
  /// SLAM corrected the map: the current target moves with it.
  void reanchor(const Pose2& correction);
  const TargetChoice& last() const { return choice_; }

 private:
  /// The best reachable frontier cell skipped because it was given up (kNone: none).
  struct Retry {
    double utility = -std::numeric_limits<double>::infinity();
    GridIndex cell;
    std::size_t cluster = 0;
    double cost_m = 0.0;
    double failures = 0.0;
  };
  void choose_retry(const Retry& retry, const std::vector<FrontierCluster>& clusters,
                    const ExploredGrid& grid, const ChoiceRequest& request);
  void choose_help(FrontierMap& frontier, TravelCostField& field, const ClearanceMap& clearance,
                   const ExploredGrid& grid, const FailureMemory& memory,
                   const ChoiceRequest& request);

  GlobalConfig config_;
  TargetChoice choice_;
  bool has_target_ = false;
  Vec2 target_map_ = Vec2::Zero();
  std::vector<double> gain_;  ///< per cluster
  UnknownPocketBuffers pocket_;
};

}  // namespace rb5
