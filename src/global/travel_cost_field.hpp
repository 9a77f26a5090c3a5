// Travel cost over the explored grid from the robot: Dijkstra over seen free cells whose
// clearance (ClearanceMap) keeps the robot's footprint clear, each step's length weighted up near
// walls so that paths run down the middle of corridors. Run step by step (next()), so that a
// caller choosing among frontiers can stop as soon as no farther cell can win; the path to any
// reached cell follows the costs down to the robot.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"
#include "global/clearance_map.hpp"
#include "global/zeroed_cells.hpp"

namespace rb5 {

struct TravelCostParams {
  /// Cells nearer than this to an occupied cell are not passable [m] (half width + margin).
  double min_clearance_m = 0.48;
  /// Below this clearance a step costs up to 1 + centre_weight times its length [m, -].
  double prefer_clearance_m = 1.0;
  double centre_weight = 4.0;
  /// Cells within this of the start are passable whatever their clearance [m].
  double start_free_radius_m = 0.6;
  /// Places to keep away from (where the robot could not go on and a person had to help) with
  /// their weights: a step within avoid_radius_m of one costs 1 + its weight times more (the
  /// weights of all near places add up) [m, -].
  std::vector<std::pair<Vec2, double>> avoid_map;
  double avoid_radius_m = 1.5;
};

class TravelCostField {
 public:
  TravelCostField();

  /// Starts a search from `start_map` over `grid` (both must outlive the search's use). Returns
  /// false (nothing reached) when the start is outside the grid or not on a seen free cell.
  bool begin(const ExploredGrid& grid, const ClearanceMap& clearance, const Vec2& start_map,
             const TravelCostParams& params);
  /// Settles the next cell (lowest cost first): false when every reachable cell is settled.
  bool next(GridIndex& cell, double& cost);
  /// Settles every remaining reachable cell.
  void run_to_end();

  /// The cost of a reached cell (settled, or queued with a cost that a path achieves); +inf
  /// otherwise. Costs are in metres of weighted travel.
  double cost(const GridIndex& cell) const;
  bool reached(const GridIndex& cell) const;
  /// Cells settled so far, in order of cost.
  const std::vector<GridIndex>& settled() const { return settled_; }
  /// The path from the start to a reached `goal` (map frame, cell centres, start cell first);
  /// false when the goal was not reached.
  bool path_to(const GridIndex& goal, std::vector<Vec2>& path_map) const;
  /// The largest cost settled so far (a lower bound on every cell not yet settled).
  double frontier_cost() const { return frontier_cost_; }

 private:
  std::size_t flat(const GridIndex& i) const {
    return static_cast<std::size_t>(i.iy) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(i.ix);
  }
  bool passable(const GridIndex& i) const;
  double avoid_weight(const GridIndex& i) const;

  const ExploredGrid* grid_ = nullptr;
  const ClearanceMap* clearance_ = nullptr;
  TravelCostParams params_;
  Vec2 start_map_ = Vec2::Zero();
  int width_ = 0;
  int height_ = 0;
  // Per cell: base_ = reached in this search, base_ + 1 = settled; anything else = not reached
  // (no per-search reset of the whole grid).
  std::uint32_t base_ = 0;
  ZeroedCells<std::uint32_t> stamp_;
  ZeroedCells<float> cost_;  ///< per cell, valid when stamped
  std::vector<std::pair<float, std::int32_t>> heap_;
  std::vector<GridIndex> settled_;
  double frontier_cost_ = 0.0;
};

}  // namespace rb5
