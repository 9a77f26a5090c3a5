// The global planner under explore_lite: move_base's default navfn on a costmap_2d global
// costmap, reduced to what decides the path: the occupied cells inflated by the inflation layer
// (cells within the inscribed radius are impassable, cost decays exponentially out to the
// inflation radius), unknown cells passable at navfn's near-obstacle cost (allow_unknown, its
// default), a goal in an impassable cell is no plan (default_tolerance 0). The search is A* over
// 8-neighbours with navfn's cell costs (neutral 50 + 0.8 x costmap cost), which gives navfn's
// optimal path up to its interpolation.
#pragma once

#include <cstdint>
#include <vector>

#include "baselines/frontier/cost_grid.hpp"
#include "common/geometry.hpp"

namespace rb5::baselines {

struct GridPathParams {
  double inscribed_radius_m = 0.381;  ///< the robot's half width (rb5's robot) [m]
  double inflation_radius_m = 0.55;   ///< costmap_2d's default [m], >= inscribed radius
  double cost_scaling_factor = 10.0;  ///< costmap_2d's default [1/m], > 0
  bool allow_unknown = true;          ///< navfn's default
  /// navfn clears the robot's own cell; near a wall (pose drift) the robot would have no way
  /// out of the inscribed zone, so inscribed cells this near the start are passable too [m].
  double escape_radius_m = 0.5;
};

/// Throws std::invalid_argument naming the bad field.
void validate(const GridPathParams& params);

/// costmap_2d's inflation of a 0/254/255 grid: 254 lethal, 253 inscribed (unknown cells too),
/// 1..252 decaying to the inflation radius, unknown otherwise kept at 255.
CostGrid inflate(const CostGrid& grid, const GridPathParams& params);

struct GridPath {
  bool found = false;
  std::vector<Vec2> waypoints_map;  ///< cell centres from the start to the goal
  double cost = 0.0;                ///< navfn cost units
};

/// The cheapest path from `start_map` to `goal_map` over an inflated grid (see inflate()).
GridPath plan_grid_path(const CostGrid& inflated, const Vec2& start_map, const Vec2& goal_map,
                        const GridPathParams& params);

}  // namespace rb5::baselines
