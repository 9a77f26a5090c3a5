// explore_lite's frontier search (hrnr/m-explore, frontier_search.cpp) as it ships, on a cost
// grid. Kept as in the original, quirks included (docs/baselines.md):
//  - frontier cells are UNKNOWN cells with a free 4-neighbour (not free cells next to unknown);
//  - the search is a BFS over 4-neighbours from the free cell nearest the robot (8-neighbour
//    BFS), entering a neighbour whose cost is <= the current cell's;
//  - a frontier is the 8-connected cluster of frontier cells grown from the first one met;
//    `size` starts at 1 for that first cell, but its position enters neither the centroid sum
//    nor the minimum distance; the centroid is the sum over the other cells divided by `size`
//    (so it is pulled towards the SLAM map's origin by 1/size);
//  - `min_distance` is the straight-line distance from the robot's cell to the nearest of those
//    cells [m], and the cost multiplies it by the resolution once more:
//    cost = potential_scale * min_distance * resolution - gain_scale * size * resolution;
//  - clusters with size * resolution < min_frontier_size are dropped; the rest are sorted by
//    cost (ascending).
#pragma once

#include <cstddef>
#include <vector>

#include "baselines/frontier/cost_grid.hpp"
#include "common/geometry.hpp"

namespace rb5::baselines {

struct FrontierSearchParams {
  double potential_scale = 3.0;       ///< explore.launch's value (the code's default is 1e-3)
  double gain_scale = 1.0;            ///< explore.launch's value
  double min_frontier_size_m = 0.75;  ///< explore.launch's value (the code's default is 0.5)
};

struct Frontier {
  std::size_t size = 0;       ///< cells (the first one counted, see above)
  double min_distance = 0.0;  ///< explore_lite's units: metres in its map frame
  double cost = 0.0;
  Vec2 initial_map = Vec2::Zero();   ///< the first cell met
  Vec2 middle_map = Vec2::Zero();    ///< the cell nearest the robot
  Vec2 centroid_map = Vec2::Zero();  ///< the goal explore_lite sends
  std::vector<Vec2> points_map;      ///< the cells after the first one
};

/// explore_lite's FrontierSearch::searchFrom(). `slam_origin_map` is the origin of the SLAM
/// map frame (gmapping: where the robot started): explore_lite computes in that frame, and the
/// centroid quirk pulls towards it. Empty when the robot is off the grid.
std::vector<Frontier> search_frontiers(const CostGrid& grid, const Vec2& robot_map,
                                       const Vec2& slam_origin_map,
                                       const FrontierSearchParams& params);

}  // namespace rb5::baselines
